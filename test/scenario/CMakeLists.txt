# Scenario tests: operator profiles evaluated against hand-computed values (Profile*), the scenario
# loader on valid and broken files (Scenario*), and every shipped config/scenarios/*.yaml loading.
add_executable(test_scenario_profile profile_test.cpp)
target_link_libraries(test_scenario_profile PRIVATE orbit_fw orbit_test_alloc GTest::gtest_main
                      orbit_warnings)
gtest_discover_tests(test_scenario_profile)

add_executable(test_scenario_loader scenario_test.cpp)
target_link_libraries(test_scenario_loader PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_scenario_loader PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_scenario_loader)
