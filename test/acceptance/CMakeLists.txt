# The paper's two cases and the safety scenarios, run in lockstep and judged from their logs.
add_executable(test_scenario_acceptance scenario_acceptance_test.cpp)
target_link_libraries(test_scenario_acceptance PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_scenario_acceptance PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_scenario_acceptance DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The orbitd executable on a scenario, as the README's main job runs it: exit 0, a log, the
# paper's figure set; and a broken scenario file refused with file:line and exit 1.
set(ORBIT_SCENARIO_DIR ${CMAKE_CURRENT_BINARY_DIR}/orbitd_scenario)
file(MAKE_DIRECTORY ${ORBIT_SCENARIO_DIR})
add_test(NAME OrbitdExe.ScenarioPaperCase1
  COMMAND $<TARGET_FILE:orbitd> --config ${PROJECT_SOURCE_DIR}/config/orbitd.yaml --hal sim
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_case1.yaml --lockstep
          --log ${ORBIT_SCENARIO_DIR}/paper_case1.csv)
set_tests_properties(OrbitdExe.ScenarioPaperCase1 PROPERTIES FIXTURES_SETUP orbitd_scenario_log
  PASS_REGULAR_EXPRESSION "7500 cycles, 30 s simulated")
add_test(NAME OrbitdExe.ScenarioFigures
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_scenario_plots.py
          ${PROJECT_SOURCE_DIR}/tools/plot_run.py ${ORBIT_SCENARIO_DIR}/paper_case1.csv
          ${ORBIT_SCENARIO_DIR}/plots)
set_tests_properties(OrbitdExe.ScenarioFigures PROPERTIES FIXTURES_REQUIRED orbitd_scenario_log)
add_test(NAME OrbitdExe.BadScenarioMessage
  COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:orbitd>
          -DARGS=--config|${PROJECT_SOURCE_DIR}/config/orbitd.yaml|--scenario|${CMAKE_CURRENT_SOURCE_DIR}/data/broken_scenario.yaml|--lockstep
          -DEXPECT_RC=1
          "-DEXPECT_STDERR=orbitd: configuration error: ${CMAKE_CURRENT_SOURCE_DIR}/data/broken_scenario.yaml:3: period: must be in (0, 0.1], got -0.004"
          -P ${PROJECT_SOURCE_DIR}/test/firmware/expect_exit.cmake)

# No heap on the real-time path: the cycle against the simulator under an allocation counter.
add_executable(test_cycle_allocation cycle_allocation_test.cpp)
target_link_libraries(test_cycle_allocation PRIVATE orbit_fw orbit_test_alloc GTest::gtest_main
                      orbit_warnings)
target_compile_definitions(test_cycle_allocation PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_cycle_allocation PROPERTIES TIMEOUT 600)
