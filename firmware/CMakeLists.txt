# The operator link (packets, replay guard, key file; libsodium) and the gamepad reader and
# mapping: libraries of their own, shared by orbitd and the operator station (tools/orbit-ocu).
include(${CMAKE_CURRENT_SOURCE_DIR}/link.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/gamepad.cmake)

# orbit_fw: config and robot-description loading, the cycle, supervisor, orbitd.
add_library(orbit_fw STATIC
  src/robot_description.cpp
  src/config.cpp
  src/yaml_values.cpp
  src/cli.cpp
  src/sim_setup.cpp
  src/demo.cpp
)
target_include_directories(orbit_fw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orbit_fw PUBLIC orbit_sim orbit_hal orbit_control orbit_link orbit_gamepad yaml-cpp
                      urdfdom::urdfdom_model PRIVATE orbit_warnings)

# The configuration orbitd uses without --config (and without $ORBITD_CONFIG): the source tree's
# by default, so a build runs in place; a packaged build sets e.g. /etc/orbit/orbitd.yaml.
set(ORBIT_DEFAULT_CONFIG "${PROJECT_SOURCE_DIR}/config/orbitd.yaml" CACHE FILEPATH
    "Configuration file orbitd reads when neither --config nor ORBITD_CONFIG is given")
set(ORBIT_DEFAULT_SCENARIO "${PROJECT_SOURCE_DIR}/config/scenarios/paper_case1.yaml" CACHE FILEPATH
    "Scenario of a timing run without --scenario (a packaged build: /usr/share/orbit/scenarios/...)")
set_source_files_properties(src/cli.cpp PROPERTIES
    COMPILE_DEFINITIONS
    "ORBIT_DEFAULT_CONFIG=\"${ORBIT_DEFAULT_CONFIG}\";ORBIT_DEFAULT_SCENARIO=\"${ORBIT_DEFAULT_SCENARIO}\"")

include(timing.cmake)
target_link_libraries(orbit_fw PUBLIC orbit_timing Threads::Threads)

# The base scanner's thread (SCIP driver), the scan memory, orbit-depthd (issue 8).
include(scanner.cmake OPTIONAL)
include(obstacles.cmake OPTIONAL)
include(depthd/depthd.cmake OPTIONAL)

add_executable(orbitd src/main.cpp)
target_link_libraries(orbitd PRIVATE orbit_fw orbit_warnings)

# Scenarios for lockstep runs (issue 4; owned by the scenario work).
target_sources(orbit_fw PRIVATE
  src/scenario.cpp
)

# The control cycle (issue 4).
target_sources(orbit_fw PRIVATE
  src/cycle.cpp
  src/ray_fan_object_point.cpp
  src/range_sensor_setup.cpp
  src/supervisor.cpp
  src/rt_loop.cpp
  src/run_log.cpp
  src/realtime.cpp
  src/sd_notify.cpp
  src/telemetry_writer.cpp
  src/realtime_run.cpp
  src/can_drives.cpp
  src/operator_scaling.cpp
  src/status_report.cpp
  src/udp_operator_link.cpp
  src/joystick_input.cpp
)
target_sources(orbit_fw PRIVATE
  src/controller_setup.cpp
  src/safety_text.cpp
  src/scenario_run.cpp
)
