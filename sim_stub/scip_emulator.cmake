# SCIP 2.0 scanner emulator: orbit_scip_emu (the responder, its pty server, the scene scan
# source) and the orbit-scip-emu program (sim_stub/emu/scip_main.cpp).
add_library(orbit_scip_emu STATIC)
target_sources(orbit_scip_emu PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/scip_emulator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/scip_pty_server.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/scene_scan_source.cpp
)
target_include_directories(orbit_scip_emu PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(orbit_scip_emu PUBLIC orbit_sim orbit_hal PRIVATE orbit_warnings util)

# orbit_fw only for fw::load_scenario (--scenario): the library itself stays below firmware.
add_executable(orbit-scip-emu ${CMAKE_CURRENT_LIST_DIR}/emu/scip_main.cpp)
target_link_libraries(orbit-scip-emu PRIVATE orbit_scip_emu orbit_fw orbit_warnings)
