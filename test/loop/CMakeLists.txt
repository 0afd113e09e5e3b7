# The real-time loop around the cycle: schedule, overruns, stop requests (lockstep, exact), the
# no-allocation and no-page-fault proof over 100 000 cycles on both clocks, and orbitd as a process
# (signals, missing privileges, the timing report).
add_executable(test_rt_loop rt_loop_test.cpp notify_test.cpp)
target_link_libraries(test_rt_loop PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_rt_loop PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_rt_loop PROPERTIES TIMEOUT 120)

add_executable(test_rt_allocation rt_allocation_test.cpp)
target_link_libraries(test_rt_allocation PRIVATE orbit_fw orbit_test_alloc GTest::gtest_main
                      orbit_warnings)
target_compile_definitions(test_rt_allocation PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Under ASan + UBSan (a Debug build, 10-20x slower) the same runs check memory safety over 10 000
# cycles; the 100 000-cycle proof and the page-fault count belong to the normal build (the
# sanitizer maps its shadow memory lazily, so its own page faults would be counted).
if(ORBIT_SANITIZE)
  target_compile_definitions(test_rt_allocation PRIVATE ORBIT_RT_ALLOCATION_CYCLES=10000
                             ORBIT_SANITIZED=1)
endif()
# The real-clock run lasts 100 000 cycles of 0.5 ms: about 50 s. RUN_SERIAL: a real-clock run
# measures nothing useful while the other core is busy with another test.
gtest_discover_tests(test_rt_allocation PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

set(ORBIT_PROCESS_TEST ${CMAKE_CURRENT_SOURCE_DIR}/orbitd_process_test.py)
set(ORBIT_PROCESS_DIR ${CMAKE_CURRENT_BINARY_DIR}/process)
foreach(check sigterm sigint no_privileges timing_run)
  add_test(NAME OrbitdProcess.${check}
    COMMAND /usr/bin/python3 ${ORBIT_PROCESS_TEST} ${check} $<TARGET_FILE:orbitd>
            ${PROJECT_SOURCE_DIR} ${ORBIT_PROCESS_DIR}/${check})
  set_tests_properties(OrbitdProcess.${check} PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  if(ORBIT_SANITIZE)
    set_tests_properties(OrbitdProcess.${check} PROPERTIES ENVIRONMENT ORBIT_SANITIZED=1)
  endif()
endforeach()
