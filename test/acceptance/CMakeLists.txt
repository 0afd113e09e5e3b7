# The paper's two cases and the safety scenarios, run in lockstep and judged from their logs.
add_executable(test_scenario_acceptance scenario_acceptance_test.cpp)
target_link_libraries(test_scenario_acceptance PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_scenario_acceptance PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_scenario_acceptance DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
