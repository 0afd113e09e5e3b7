# orbitd with every device emulated over its real protocol (TMCL on socketpairs, SCIP 2.0 on a
# pty, depth datagrams on a Unix socket), all from orbit-drive-emu: the paper case about the
# estimated pivot with the simulator's acceptance, and the scanner's and the camera's faults.
# RUN_SERIAL: real-clock runs.
set(ORBIT_SENSORS_PROCESS_TEST ${CMAKE_CURRENT_SOURCE_DIR}/orbitd_sensors_process_test.py)
foreach(check paper scip_garbage scip_stall scip_unplug depth_stop)
  add_test(NAME OrbitdSensors.${check}
    COMMAND /usr/bin/python3 ${ORBIT_SENSORS_PROCESS_TEST} ${check} $<TARGET_FILE:orbitd>
            $<TARGET_FILE:orbit-drive-emu> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/process/${check})
  set_tests_properties(OrbitdSensors.${check} PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endforeach()
