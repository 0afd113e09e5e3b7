# orbitd with every device emulated over its real protocol (TMCL on socketpairs, SCIP 2.0 on a
# pty, depth datagrams on a Unix socket), all from orbit-drive-emu: the paper case about the
# estimated pivot with the simulator's acceptance, and the scanner's and the camera's faults.
# RUN_SERIAL: real-clock runs.
# Not in a sanitizer build: there the emulator needs about 200 ms to render one depth frame (30 Hz
# needs 33 ms) and misses the drives' reply deadline, so the runs would test the build, not
# orbitd. The code these runs join up runs under ASan/UBSan in its own suites: test_depth,
# test_scip_driver, test_emulated_sensors (the emulator program with both sensors), test_can.
if(ORBIT_SANITIZE)
  return()
endif()
set(ORBIT_SENSORS_PROCESS_TEST ${CMAKE_CURRENT_SOURCE_DIR}/orbitd_sensors_process_test.py)
foreach(check paper scip_garbage scip_stall scip_unplug depth_stop)
  add_test(NAME OrbitdSensors.${check}
    COMMAND /usr/bin/python3 ${ORBIT_SENSORS_PROCESS_TEST} ${check} $<TARGET_FILE:orbitd>
            $<TARGET_FILE:orbit-drive-emu> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/process/${check})
  set_tests_properties(OrbitdSensors.${check} PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endforeach()
