# TMCL drive emulator: orbit_drive_emu library and the orbit-drive-emu program.
# The library is the emulator core (motors, modules, faults), its command-line parser and its
# poll loop; the program only wires them to sockets and signals (sim_stub/emu/main.cpp).
add_library(orbit_drive_emu STATIC)
target_sources(orbit_drive_emu PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/tmcl_emulator_motor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/tmcl_emulator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/tmcl_emulator_cli.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/tmcl_emulator_server.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/emulated_robot_pose.cpp
)
target_include_directories(orbit_drive_emu PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(orbit_drive_emu PUBLIC orbit_hal orbit_control PRIVATE orbit_warnings)

# The program also serves the emulated robot's range sensors (emu/emulated_sensors.cpp): it
# composes the scene and renderer (orbit_sim, orbit_depth_image), the SCIP emulator, orbit-depthd's
# pipeline and orbit_fw's config/scenario loaders. Only the program links them; the library
# stays below firmware.
add_executable(orbit-drive-emu
  ${CMAKE_CURRENT_LIST_DIR}/emu/main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/emu/emulated_sensors.cpp
)
target_link_libraries(orbit-drive-emu PRIVATE orbit_drive_emu orbit_scip_emu orbit_depth_image
                      orbit_depthd orbit_fw orbit_warnings)
if(DEFINED ORBIT_DEFAULT_CONFIG)
  set(orbit_drive_emu_default_config "${ORBIT_DEFAULT_CONFIG}")
else()  # firmware/ (configured after sim_stub/) defines the cache entry with this default
  set(orbit_drive_emu_default_config "${PROJECT_SOURCE_DIR}/config/orbitd.yaml")
endif()
target_compile_definitions(orbit-drive-emu PRIVATE
  ORBIT_DEFAULT_CONFIG="${orbit_drive_emu_default_config}")
