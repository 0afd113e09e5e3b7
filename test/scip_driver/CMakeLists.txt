# The SCIP driver end to end: serial set-up, hal::scip::ScipDevice and fw::ScannerThread against
# sim::ScipEmulator on a real pseudo-terminal, and the emulator's replies byte for byte.
add_executable(test_scip_driver
  serial_open_test.cpp
  scip_emulator_test.cpp
  scip_device_test.cpp
  scanner_thread_test.cpp
)
target_link_libraries(test_scip_driver PRIVATE orbit_fw orbit_scip_emu orbit_test_alloc
                      GTest::gtest_main Threads::Threads orbit_warnings)
gtest_discover_tests(test_scip_driver DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
