# QP solver tests (issue 3) and, with ORBIT_BUILD_BENCHMARKS, the Google Benchmark target bench_qp.
add_executable(test_qp
  test_bench_family.cpp
  test_qp_kkt.cpp
  test_qp_bruteforce.cpp
  test_qp_status.cpp
)
target_include_directories(test_qp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_qp PRIVATE orbit_qp orbit_qp_bench_family orbit_test_alloc
                      GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_qp DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(ORBIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_qp bench_qp.cpp)
  target_include_directories(bench_qp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bench_qp PRIVATE orbit_qp orbit_qp_bench_family benchmark::benchmark
                        orbit_warnings)
  target_compile_options(bench_qp PRIVATE -O3)
endif()
