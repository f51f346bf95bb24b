# rall_sim (datasets/sim/): the radar simulator and the procedural world. Depends on core only,
# never on the rest of datasets.
add_subdirectory(sim)

# rall_datasets: dataset and release adapters. Depends on core, metrics (for trajectory I/O) and
# rall_sim (sequences render missing simulated frames on demand, and write simulated layouts).
add_library(rall_datasets STATIC
  src/release_catalog.cpp
  src/png_file.cpp
  src/png_decode.cpp
  src/robotcar_radar.cpp
  src/robotcar_odometry.cpp
  src/mulran_radar.cpp
  src/mulran_global_pose.cpp
  src/polar_to_cartesian.cpp
  src/radar_file.cpp
  src/lidar_cloud_io.cpp
  src/lidar_map_builder.cpp
  src/radar_texture_stats.cpp
  src/radar_map_alignment.cpp
  src/pose_file.cpp
  src/sequence_json.cpp
  src/sequence.cpp
  src/sweep_instant.cpp
  src/sequence_kinds.cpp
  src/simulated_sequence.cpp
  src/named_sequences.cpp
  src/model_scan.cpp
  src/scan_filter.cpp
  src/radar_realism_stats.cpp
  src/scan_augmentation.cpp
)
target_include_directories(rall_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# libdeflate inflates PNG image data about twice as fast as zlib (the radar reader's cost).
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
target_include_directories(rall_datasets PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
target_link_libraries(rall_datasets PUBLIC rall_core rall_metrics rall_sim PRIVATE rall_warnings
                      ${LIBDEFLATE_LIBRARY})
