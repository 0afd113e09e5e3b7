# orbit_fw: config and robot-description loading, the cycle, supervisor, orbitd.
add_library(orbit_fw STATIC
  src/robot_description.cpp
  src/config.cpp
)
target_include_directories(orbit_fw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_fw PUBLIC orbit_sim orbit_hal orbit_control yaml-cpp urdfdom::urdfdom_model PRIVATE orbit_warnings)
