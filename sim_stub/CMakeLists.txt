# orbit_sim: the kinematic simulator behind the HAL interfaces.
add_library(orbit_sim INTERFACE)
target_include_directories(orbit_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_sim INTERFACE orbit_hal orbit_control)
