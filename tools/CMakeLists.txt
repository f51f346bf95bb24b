# tools/: the `rall` command line and the library behind it (reports, tables, checks, plots).
# May depend on core, datasets and metrics; nothing depends on tools.
add_library(rall_tools_lib STATIC
  lib/src/map_overlay.cpp
  lib/src/provenance.cpp
  lib/src/report_check.cpp
  lib/src/ro_table.cpp
  lib/src/line_plot.cpp
  lib/src/sim_vs_real.cpp
  lib/src/real_samples.cpp
  lib/src/real_radar_table.cpp
  lib/src/tracking_table.cpp
  lib/src/tracking_table_document.cpp
  lib/src/table_document.cpp
  lib/src/reproduce_profiles.cpp
  lib/src/reproduce_plan.cpp
  lib/src/reproduce_slurm.cpp
  lib/src/reproduce_tables.cpp
  lib/src/paper_tables_tracking.cpp
  lib/src/paper_tables_timing.cpp
  lib/src/paper_tables_measurement.cpp
  lib/src/paper_tables_config.cpp
  lib/src/box_plot.cpp
  lib/src/pooled_tracking.cpp
  lib/src/picture_file.cpp
  lib/src/json_file.cpp
  lib/src/data_home.cpp
)
target_include_directories(rall_tools_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib/include)

# The commit is fixed when the binary is built (provenance and --version do not run git).
set(RALL_BUILD_COMMIT_CPP ${CMAKE_BINARY_DIR}/generated/build_commit.cpp)
add_custom_target(rall_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${RALL_BUILD_COMMIT_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_build_commit.cmake
  BYPRODUCTS ${RALL_BUILD_COMMIT_CPP}
  COMMENT "Recording the source commit")
add_library(rall_build_info STATIC ${RALL_BUILD_COMMIT_CPP})
add_dependencies(rall_build_info rall_build_commit)
target_link_libraries(rall_tools_lib PRIVATE rall_build_info)
target_link_libraries(rall_tools_lib
  PUBLIC rall_metrics rall_datasets rall_core nlohmann_json::nlohmann_json
  PRIVATE ${OpenCV_LIBS} OpenSSL::Crypto rall_warnings)
target_compile_definitions(rall_tools_lib PRIVATE RALL_VERSION="${PROJECT_VERSION}"
                                                  RALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(rall
  main.cpp
  cli_evaluation.cpp
  cli_tables.cpp
  cli_examples.cpp
  cli_datasets.cpp
  cli_localization.cpp
  cli_reproduce.cpp
  commands/reproduce.cpp
  commands/sequence_inputs.cpp
  commands/train.cpp
  commands/track.cpp
  commands/track_outputs.cpp
  commands/track_diagnostics.cpp
  commands/track_resume.cpp
  commands/search.cpp
  commands/check.cpp
  commands/demo.cpp
  commands/embed.cpp
  commands/evaluate.cpp
  commands/dataset_pose_files.cpp
  commands/evaluate_plots.cpp
  commands/convert.cpp
  commands/radar_to_cart.cpp
  commands/summary.cpp
  commands/table_ro.cpp
  commands/map_build.cpp
  commands/world.cpp
  commands/sim_compare.cpp
  commands/sim_clearance.cpp
  commands/table_real.cpp
  commands/simulate.cpp
  commands/frame_span.cpp
  commands/odometry.cpp
)
target_include_directories(rall PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rall PRIVATE rall_tools_lib rall_datasets rall_core_nn CLI11::CLI11 rall_warnings)
