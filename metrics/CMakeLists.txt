# rall_metrics: trajectory I/O and metrics. Depends on rall_base, Eigen and nlohmann-json only,
# never on the rest of core.
add_library(rall_metrics STATIC
  src/alignment.cpp
  src/association.cpp
  src/ate.cpp
  src/kitti_drift.cpp
  src/nees.cpp
  src/number_table.cpp
  src/offset_error.cpp
  src/report.cpp
  src/rpe.cpp
  src/rpg_relative.cpp
  src/stats.cpp
  src/trajectory.cpp
  src/trajectory_io.cpp
)
target_include_directories(rall_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Linked into the Python module (a shared object) as well as the executables.
set_target_properties(rall_metrics PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(rall_metrics PUBLIC rall_base Eigen3::Eigen nlohmann_json::nlohmann_json
                                   PRIVATE rall_warnings)
# GCC 12 reports a false -Wstringop-overread inside Eigen's 2-D Umeyama (a vectorised copy of a
# 2-vector into a 3x3 block, reported in emmintrin.h); silence it for that file only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/alignment.cpp PROPERTIES COMPILE_OPTIONS -Wno-stringop-overread)
endif()
