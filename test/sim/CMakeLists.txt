# Simulator tests: dynamics and time (Sim*), ray casting (RayCast*), simulated devices (Sim*).
add_executable(test_sim
  sim_dynamics_test.cpp
  ray_cast_test.cpp
  sim_devices_test.cpp
)
target_link_libraries(test_sim PRIVATE orbit_sim orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_sim PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sim)

# Its own executable: it replaces the global operator new/delete to count allocations.
add_executable(test_sim_alloc sim_alloc_test.cpp)
target_link_libraries(test_sim_alloc PRIVATE orbit_sim orbit_fw GTest::gtest_main orbit_warnings)
target_compile_definitions(test_sim_alloc PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sim_alloc)
