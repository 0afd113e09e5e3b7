# The wrist depth path (issue 8, part 2): the datagram, the Unix socket receiver/sender, the
# depth image -> ROI rays conversion, orbit-depthd's pipeline on rendered images, and the
# orbit-depthd executable without a camera.
add_executable(test_depth
  depth_packet_test.cpp
  depth_socket_test.cpp
  frame_to_rays_test.cpp
  depth_pipeline_test.cpp
)
target_link_libraries(test_depth PRIVATE orbit_depthd orbit_depth_image orbit_test_alloc
                      GTest::gtest_main Threads::Threads orbit_warnings)
gtest_discover_tests(test_depth)

# frame -> packet -> socket time per 640 x 480 frame (a measurement tool, not a test: tests never
# assert wall-clock times).
add_executable(depth_pipeline_timing depth_pipeline_timing.cpp)
target_link_libraries(depth_pipeline_timing PRIVATE orbit_depthd orbit_depth_image orbit_warnings)

if(TARGET orbit-depthd)
  add_test(NAME DepthdExe.NoDeviceMessage
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:orbit-depthd>
            -DARGS=--socket|${CMAKE_CURRENT_BINARY_DIR}/no_device.sock
            -DEXPECT_RC=1
            "-DEXPECT_STDERR_REGEX=^orbit-depthd: no OpenNI2 depth device found: .*\\(is it plugged in, udev rules\\?\\)$"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_regex.cmake)
  if(ORBIT_SANITIZE)
    # OpenNI2's driver modules leak a few kB at shutdown (frames in dlclose()d modules, so no
    # suppression can name them): leak checking off for this process only, the rest stays on.
    set_tests_properties(DepthdExe.NoDeviceMessage PROPERTIES
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  add_test(NAME DepthdExe.UsageWithoutSocket
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:orbit-depthd> -DARGS=--device|x
            -DEXPECT_RC=1 "-DEXPECT_STDERR_REGEX=^orbit-depthd: --socket PATH is required\nusage: "
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_regex.cmake)
endif()
