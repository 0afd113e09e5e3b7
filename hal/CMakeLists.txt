# orbit_hal: the device interfaces (Arm, Base, RangeSensor, Clock) and the SocketCAN HAL: CAN
# transport, TMCL codec and exchange, youBot unit conversions, bus budget, the youBot drivers.
add_library(orbit_hal STATIC
  src/tmcl.cpp
  src/youbot_units.cpp
  src/tmcl_exchange.cpp
  src/tmcl_drive_group.cpp
  src/bus_budget.cpp
  src/youbot_can_drives.cpp
)
target_include_directories(orbit_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_hal PUBLIC orbit_control PRIVATE orbit_warnings)
# The CAN socket transport (its own file so its sources are listed in one place).
include(${CMAKE_CURRENT_SOURCE_DIR}/can_transport.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scip.cmake OPTIONAL)
# The wrist depth datagram and its Unix socket receiver/sender (orbit-depthd -> orbitd).
include(${CMAKE_CURRENT_SOURCE_DIR}/depth.cmake OPTIONAL)
