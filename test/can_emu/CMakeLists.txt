# TMCL drive emulator tests: the emulated modules (TmclEmulator*, EmulatedMotor*, YoubotBusLayout*),
# watchdog and fault injection (EmuWatchdog*, EmuFaults*), the command line (EmuCli*) and the
# orbit-drive-emu program over socketpairs (OrbitDriveEmu*).
add_executable(test_can_emu
  tmcl_emulator_test.cpp
  tmcl_emulator_faults_test.cpp
  tmcl_emulator_cli_test.cpp
  orbit_drive_emu_program_test.cpp
)
target_link_libraries(test_can_emu PRIVATE orbit_drive_emu GTest::gtest_main orbit_warnings)
target_compile_definitions(test_can_emu PRIVATE ORBIT_DRIVE_EMU="$<TARGET_FILE:orbit-drive-emu>")
add_dependencies(test_can_emu orbit-drive-emu)
gtest_discover_tests(test_can_emu)

# The emulated robot's pose and range sensors (EmulatedRobotPose*, OrbitDriveEmuSensors*): a
# separate executable because it needs orbit_fw (config, URDF and scenario loaders).
add_executable(test_emulated_sensors emulated_sensors_test.cpp)
target_link_libraries(test_emulated_sensors PRIVATE orbit_drive_emu orbit_fw GTest::gtest_main
                      orbit_warnings)
target_compile_definitions(test_emulated_sensors PRIVATE
  ORBIT_DRIVE_EMU="$<TARGET_FILE:orbit-drive-emu>" ORBIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_emulated_sensors orbit-drive-emu)
gtest_discover_tests(test_emulated_sensors)
