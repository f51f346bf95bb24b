include(GoogleTest)

# rall_add_test(NAME src... LIBS lib...): one GoogleTest binary, its cases registered with CTest.
function(rall_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main rall_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                             ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE RALL_SHARED_DATA_DIR="${RALL_SHARED_DATA_DIR}"
                                             RALL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             RALL_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(metrics)
add_subdirectory(tools)
add_subdirectory(datasets)
