# The base laser's scan memory (fw::ObstacleMemory): clusters, memory, clearing, capacity.
add_executable(test_obstacles obstacle_memory_test.cpp)
target_link_libraries(test_obstacles PRIVATE orbit_fw orbit_sim GTest::gtest_main orbit_warnings)
target_compile_definitions(test_obstacles PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_obstacles)

# Its own executable: orbit_test_alloc replaces the global allocator to count allocations.
add_executable(test_obstacles_alloc obstacle_memory_alloc_test.cpp)
target_link_libraries(test_obstacles_alloc PRIVATE orbit_fw orbit_sim orbit_test_alloc
                      GTest::gtest_main orbit_warnings)
target_compile_definitions(test_obstacles_alloc PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_obstacles_alloc)

# integrate() time per 683-ray scan (p50/p99/max); prints, asserts nothing.
if(ORBIT_BUILD_BENCHMARKS)
  add_executable(bench_obstacle_memory bench_obstacle_memory.cpp)
  target_link_libraries(bench_obstacle_memory PRIVATE orbit_fw orbit_sim orbit_warnings)
  target_compile_definitions(bench_obstacle_memory PRIVATE ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
