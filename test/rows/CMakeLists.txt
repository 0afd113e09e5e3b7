# Constraint rows of the controller against finite differences and exact geometry.
add_executable(test_control_rows rows_fd_test.cpp controller_test.cpp brake_test.cpp)
target_include_directories(test_control_rows PRIVATE ${PROJECT_SOURCE_DIR}/test/control)
target_link_libraries(test_control_rows PRIVATE orbit_control GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_control_rows)

if(ORBIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_controller bench_controller.cpp)
  target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/test/control)
  target_link_libraries(bench_controller PRIVATE orbit_control benchmark::benchmark orbit_warnings)
endif()
