# Timing-run statistics and report (issue 5): LatencyHistogram, LoopStats, the JSON report and
# summary. orbit_timing comes from firmware/timing.cmake; include it here until the firmware
# CMakeLists does.
if(NOT TARGET orbit_timing)
  include(${PROJECT_SOURCE_DIR}/firmware/timing.cmake)
endif()

add_executable(test_timing histogram_test.cpp loop_stats_test.cpp report_test.cpp)
target_link_libraries(test_timing PRIVATE orbit_timing GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_timing PROPERTIES TIMEOUT 120)

# Separate executable: the allocation counter interposes malloc for the whole program.
add_executable(test_timing_alloc allocation_test.cpp)
target_include_directories(test_timing_alloc PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
target_link_libraries(test_timing_alloc PRIVATE orbit_test_alloc GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_timing_alloc)

# An independent parser: Debian's Python reads the generated report strictly (NaN rejected).
add_executable(timing_report_generator report_generator.cpp)
target_link_libraries(timing_report_generator PRIVATE orbit_timing orbit_warnings)
find_program(ORBIT_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ORBIT_SYSTEM_PYTHON)
  foreach(variant synthetic empty)
    add_test(NAME TimingReport.PythonParses_${variant}
             COMMAND sh -c "\"$1\" $2 > \"$3\" && \"$4\" \"$5\" \"$3\" $2" sh
                     $<TARGET_FILE:timing_report_generator> ${variant}
                     ${CMAKE_CURRENT_BINARY_DIR}/report_${variant}.json ${ORBIT_SYSTEM_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py)
    set_tests_properties(TimingReport.PythonParses_${variant} PROPERTIES
                         PASS_REGULAR_EXPRESSION "report ok" TIMEOUT 60)
  endforeach()
endif()

if(ORBIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_histogram bench_histogram.cpp)
  target_include_directories(bench_histogram PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
  target_link_libraries(bench_histogram PRIVATE benchmark::benchmark orbit_warnings)
endif()
