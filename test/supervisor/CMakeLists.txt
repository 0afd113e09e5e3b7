# The supervisor's state machine (hand-built evidence) and the fault table of DESIGN §5, each row
# injected through the simulator with the real Cycle in lockstep (issue 5, item 3).
add_executable(test_supervisor supervisor_state_test.cpp fault_table_test.cpp)
target_link_libraries(test_supervisor PRIVATE orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_supervisor PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_supervisor DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
