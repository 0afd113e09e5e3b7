# The base laser's scan memory (issue 8): obstacle clusters in the world frame, for the QP.
target_sources(orbit_fw PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src/obstacle_memory.cpp)
