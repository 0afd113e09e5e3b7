# The wrist depth datagram (hal/include/orbit/hal/depth/depth_packet.hpp) and its Unix datagram
# socket receiver/sender (depth_socket.hpp): orbit-depthd -> orbitd.
target_sources(orbit_hal PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/depth/depth_packet.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/depth/depth_socket.cpp
)
