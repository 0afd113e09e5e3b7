# Firmware tests: configuration loading (Config*), orbitd's command line (OrbitdCli*) and the
# demo (OrbitdDemo*), plus CTest entries that run the orbitd executable and tools/plot_run.py.
add_executable(test_firmware_config config_test.cpp)
target_link_libraries(test_firmware_config PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_firmware_config PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_firmware_config)

add_executable(test_firmware_cli cli_test.cpp)
target_link_libraries(test_firmware_cli PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_firmware_cli)

add_executable(test_firmware_demo demo_test.cpp)
target_link_libraries(test_firmware_demo PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_firmware_demo PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# OrbitdDemoLog.* checks the executable's log and runs only as the CTest entry below.
gtest_discover_tests(test_firmware_demo TEST_FILTER "-OrbitdDemoLog.*")

# The orbitd executable end to end: run the demo, check its log, plot it.
set(ORBIT_DEMO_DIR ${CMAKE_CURRENT_BINARY_DIR}/orbitd_demo)
set(ORBIT_DEMO_DURATION 3)
file(MAKE_DIRECTORY ${ORBIT_DEMO_DIR})
add_test(NAME OrbitdExe.DemoRuns
  COMMAND $<TARGET_FILE:orbitd> --config ${PROJECT_SOURCE_DIR}/config/orbitd.yaml --hal sim --demo
          --duration ${ORBIT_DEMO_DURATION} --log ${ORBIT_DEMO_DIR}/demo.csv)
set_tests_properties(OrbitdExe.DemoRuns PROPERTIES FIXTURES_SETUP orbitd_demo_log)
add_test(NAME OrbitdDemoLog.ExecutableLogIsValid
  COMMAND test_firmware_demo --gtest_filter=OrbitdDemoLog.ExecutableLogIsValid)
set_tests_properties(OrbitdDemoLog.ExecutableLogIsValid PROPERTIES
  FIXTURES_REQUIRED orbitd_demo_log
  ENVIRONMENT "ORBIT_DEMO_LOG=${ORBIT_DEMO_DIR}/demo.csv;ORBIT_DEMO_DURATION=${ORBIT_DEMO_DURATION}")
add_test(NAME OrbitdExe.PlotRun
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_plot_run.py
          ${PROJECT_SOURCE_DIR}/tools/plot_run.py ${ORBIT_DEMO_DIR}/demo.csv ${ORBIT_DEMO_DIR}/plots
          ${ORBIT_DEMO_DURATION})
set_tests_properties(OrbitdExe.PlotRun PROPERTIES FIXTURES_REQUIRED orbitd_demo_log)

# Exit codes and messages of the executable on bad input.
add_test(NAME OrbitdExe.HalCanNotBuilt COMMAND $<TARGET_FILE:orbitd> --hal can --demo)
set_tests_properties(OrbitdExe.HalCanNotBuilt PROPERTIES WILL_FAIL TRUE)
add_test(NAME OrbitdExe.BadConfigRefused
  COMMAND $<TARGET_FILE:orbitd> --config ${CMAKE_CURRENT_SOURCE_DIR}/data/broken_period.yaml --check-config)
set_tests_properties(OrbitdExe.BadConfigRefused PROPERTIES WILL_FAIL TRUE)
add_test(NAME OrbitdExe.BadConfigMessage
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:orbitd>
          -DARGS=--config|${CMAKE_CURRENT_SOURCE_DIR}/data/broken_period.yaml|--check-config
          -DEXPECT_RC=1
          "-DEXPECT_STDERR=orbitd: configuration error: ${CMAKE_CURRENT_SOURCE_DIR}/data/broken_period.yaml:35: loop.period: must be in (0, 0.1], got -0.004"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME OrbitdExe.BadArgumentExitsWith2
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:orbitd> -DARGS=--demo|--duration|-3 -DEXPECT_RC=2
          "-DEXPECT_STDERR=orbitd: --duration: expected seconds in (0, 3600], got '-3'"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME OrbitdExe.CheckConfigShipped
  COMMAND $<TARGET_FILE:orbitd> --check-config --config ${PROJECT_SOURCE_DIR}/config/orbitd.yaml)
set_tests_properties(OrbitdExe.CheckConfigShipped PROPERTIES PASS_REGULAR_EXPRESSION "orbitd.yaml: valid")

# The wrist camera's pose history and the simulator's ray fan as an object-point sensor.
add_executable(test_firmware_object_point object_point_test.cpp)
target_link_libraries(test_firmware_object_point PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
gtest_discover_tests(test_firmware_object_point)
