# orbit_test_alloc: allocation counting for "no heap on the real-time path" tests (DESIGN §3).
# One translation unit on purpose: linking the API pulls in the interposed allocator with it.
add_library(orbit_test_alloc STATIC src/allocation_counter.cpp)
target_include_directories(orbit_test_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_test_alloc PRIVATE orbit_warnings)

add_executable(test_allocation_counter test_allocation_counter.cpp)
target_link_libraries(test_allocation_counter PRIVATE orbit_test_alloc GTest::gtest_main
                      Threads::Threads orbit_warnings)
gtest_discover_tests(test_allocation_counter)
