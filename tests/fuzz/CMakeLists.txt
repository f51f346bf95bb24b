# libFuzzer targets over the parsers of the torch-free libraries (configured with -DRALL_FUZZ=ON
# and clang; scripts/run_fuzz.sh builds, seeds and runs them).
set(RALL_FUZZ_TARGETS fuzz_trajectory fuzz_radar_png fuzz_mulran_csv fuzz_json_files
                      fuzz_tensor_files)
foreach(target ${RALL_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rall_datasets rall_core rall_metrics rall_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# Small seed files generated with OpenCV (PNG kinds a scan folder can hold).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE rall_datasets rall_core)
