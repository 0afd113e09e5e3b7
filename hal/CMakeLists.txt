# orbit_hal: device interfaces (Arm, Base, RangeSensor, Clock) and, later, the SocketCAN drivers.
add_library(orbit_hal INTERFACE)
target_include_directories(orbit_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_hal INTERFACE orbit_control)
