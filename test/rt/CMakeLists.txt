# The lock-free channels between the RT thread and the non-RT threads (DESIGN §1, §3):
# SpscRing (telemetry) and Mailbox (operator commands). Header-only, so the tests use the firmware
# include directory directly instead of linking all of orbit_fw.
set(ORBIT_RT_TEST_SOURCES spsc_ring_test.cpp mailbox_test.cpp)

add_executable(test_rt ${ORBIT_RT_TEST_SOURCES} allocation_test.cpp)
target_include_directories(test_rt PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
target_link_libraries(test_rt PRIVATE orbit_test_alloc GTest::gtest_main Threads::Threads
                      orbit_warnings)
gtest_discover_tests(test_rt PROPERTIES TIMEOUT 120)

# The same semantics and stress tests under ThreadSanitizer, which checks the memory-ordering
# argument rather than just the outcome. ASan and TSan cannot be combined, so only without
# ORBIT_SANITIZE. The allocation tests stay out: TSan owns malloc, as ASan does, and the counter
# has no TSan hook mode. TSan slows the stress tests about fourfold; with the full 10^7 messages
# test_rt_tsan takes ~16 s on a loaded 2-core machine. ORBIT_RT_STRESS_MESSAGES is the knob if it
# ever needs to be smaller.
if(NOT ORBIT_SANITIZE)
  add_executable(test_rt_tsan ${ORBIT_RT_TEST_SOURCES})
  target_include_directories(test_rt_tsan PRIVATE ${PROJECT_SOURCE_DIR}/firmware/include)
  target_compile_options(test_rt_tsan PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(test_rt_tsan PRIVATE -fsanitize=thread)
  target_compile_definitions(test_rt_tsan PRIVATE ORBIT_RT_STRESS_MESSAGES=10000000)
  target_link_libraries(test_rt_tsan PRIVATE GTest::gtest_main Threads::Threads orbit_warnings)
  # halt_on_error: the first race report fails the test (TSan would otherwise only change the
  # exit code at the end).
  gtest_discover_tests(test_rt_tsan TEST_PREFIX "tsan."
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")

  # Proof that TSan works on the machine running the tests: a deliberate race must be reported.
  add_executable(test_rt_tsan_canary tsan_canary.cpp)
  target_compile_options(test_rt_tsan_canary PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(test_rt_tsan_canary PRIVATE -fsanitize=thread)
  target_link_libraries(test_rt_tsan_canary PRIVATE Threads::Threads orbit_warnings)
  add_test(NAME RtTsan.DetectsDeliberateRace COMMAND test_rt_tsan_canary)
  set_tests_properties(RtTsan.DetectsDeliberateRace PROPERTIES
    PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race" TIMEOUT 60)
endif()
