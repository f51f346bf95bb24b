rall_add_test(test_tools
  test_report_check.cpp
  test_example_loop.cpp
  LIBS rall_tools_lib)

# The RO table regenerated from the release data and checked against the committed baseline.
add_test(NAME ro_table_regression
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ro_regression.sh $<TARGET_FILE:rall>
                 ${RALL_SHARED_DATA_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ro_regression)
set_tests_properties(ro_table_regression PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
