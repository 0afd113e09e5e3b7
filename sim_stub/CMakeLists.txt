# orbit_sim: the kinematic simulator behind the HAL interfaces (scene, ray casting, dynamics,
# lockstep clock, simulated devices with fault injection).
add_library(orbit_sim STATIC
  src/scene.cpp
  src/ray_cast.cpp
  src/simulator.cpp
  src/lockstep_clock.cpp
  src/real_time_clock.cpp
  src/sim_arm.cpp
  src/sim_base.cpp
  src/sim_range_sensor.cpp
  src/sim_base_scanner.cpp
  src/sim_wrist_depth.cpp
)
target_include_directories(orbit_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_sim PUBLIC orbit_hal orbit_control PRIVATE orbit_warnings)

# The TMCL drive emulator (library + orbit-drive-emu): sources listed in emulator.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/emulator.cmake)
# The SCIP 2.0 scanner emulator on a pseudo-terminal (orbit_scip_emu, orbit-scip-emu).
include(${CMAKE_CURRENT_SOURCE_DIR}/scip_emulator.cmake OPTIONAL)
# Synthetic depth images of the scene (orbit_depth_image), for the depth pipeline's tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/depth_image.cmake OPTIONAL)
