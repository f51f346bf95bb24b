rall_add_test(test_datasets_radar
  test_robotcar_radar.cpp
  test_robotcar_odometry.cpp
  test_mulran_radar.cpp
  test_polar_to_cartesian.cpp
  test_radar_malformed.cpp
  test_azimuth_direction_on_maps.cpp
  test_png_decode.cpp
  test_sweep_instant.cpp
  LIBS rall_datasets)
# The PNG tests build their files with libdeflate (filters and chunks chosen per case).
target_link_libraries(test_datasets_radar PRIVATE ${LIBDEFLATE_LIBRARY})
target_include_directories(test_datasets_radar PRIVATE ${LIBDEFLATE_INCLUDE_DIR})

rall_add_test(test_datasets_lidar_map test_lidar_map_builder.cpp test_lidar_inputs.cpp LIBS rall_datasets)
rall_add_test(test_datasets_world test_world_generator.cpp LIBS rall_datasets)
rall_add_test(test_datasets_simulator test_radar_simulator.cpp test_route_corridor.cpp
              LIBS rall_datasets)
rall_add_test(test_datasets_sequence test_sequence.cpp LIBS rall_datasets)
rall_add_test(test_datasets_scan_filter test_scan_filter.cpp test_radar_realism_stats.cpp
              LIBS rall_datasets)
