rall_add_test(test_metrics
  test_trajectory_io.cpp
  test_ate.cpp
  test_kitti_drift.cpp
  test_rpg_relative.cpp
  test_rpe_nees_offsets.cpp
  test_cfear_fixtures.cpp
  test_association.cpp
  LIBS rall_metrics)
