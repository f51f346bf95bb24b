rall_add_test(test_metrics
  test_trajectory_io.cpp
  test_ate.cpp
  test_kitti_drift.cpp
  test_rpg_relative.cpp
  test_rpe_nees_offsets.cpp
  test_cfear_fixtures.cpp
  test_association.cpp
  LIBS rall_metrics)

# The Python module against `rall evaluate` on the CFEAR fixtures (NumPy from python3-numpy).
if(TARGET rall_metrics_python)
  add_test(NAME python_metrics_module
           COMMAND ${RALL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_module.py
                   ${CMAKE_BINARY_DIR} $<TARGET_FILE:rall> ${RALL_SHARED_DATA_DIR}
                   ${CMAKE_BINARY_DIR}/python_metrics)
  set_tests_properties(python_metrics_module PROPERTIES TIMEOUT 300)
endif()
