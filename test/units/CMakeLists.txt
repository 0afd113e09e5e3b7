# The systemd units, the install rules and the .deb (issue 5, item 7). These tests are shell
# scripts around systemd-analyze, strace, cmake --install, cpack and dpkg-deb. They need the
# Debian packages systemd, strace and dpkg-dev. A missing tool makes a test FAIL with the
# package to install; it is never skipped. vm/run_vm_test.sh (manual, not registered) runs the
# units under a real systemd in qemu.

# The units: systemd-analyze verify with no stderr at all, the required settings, and the
# security exposure threshold.
add_test(NAME Units.VerifyAndSecurity COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_units.sh)
# The checker itself: it must fail on typo'd, weakened and mis-configured copies of the units.
add_test(NAME Units.CheckerCatchesBrokenUnits
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_units.sh --self-test)

# Every system call orbitd makes is allowed by the unit's SystemCallFilter=, checked with strace.
# Units.SyscallsAllowed traces a 2 s real-time timing run against the simulator: start-up, config
# and URDF loading, mlockall, the SCHED_FIFO thread pinned to its CPU, the four threads, the timing
# report, and sd_notify. NOTIFY_SOCKET names a socket nobody listens on, so the notify calls are
# made and fail harmlessly. With RT privileges (CI runs as root) the RT calls must appear in the
# trace. RUN_SERIAL: it is a real-clock run, like OrbitdProcess.*.
# Units.SyscallCheckCatchesDenied runs the same check on a lockstep demo with file-system calls
# denied on top. It must fail and name the denied calls.
# Only without ORBIT_SANITIZE: the check is about the binary that gets deployed. A sanitizer
# runtime makes system calls of its own (for example mincore, which no group allows), and it is
# never deployed.
if(NOT ORBIT_SANITIZE)
  set(_orbit_cfg ${PROJECT_SOURCE_DIR}/config/orbitd.yaml)
  add_test(NAME Units.SyscallsAllowed
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_syscalls.sh
                   --rt-calls "mlockall sched_setscheduler sched_setaffinity clock_nanosleep socket sendto"
                   ${PROJECT_SOURCE_DIR}/config/systemd/orbitd.service $<TARGET_FILE:orbitd>
                   --config ${_orbit_cfg} --hal sim --timing-run 2
                   --report ${CMAKE_CURRENT_BINARY_DIR}/syscalls_timing.json
                   --log ${CMAKE_CURRENT_BINARY_DIR}/syscalls_timing.csv)
  set_tests_properties(Units.SyscallsAllowed PROPERTIES RUN_SERIAL TRUE ENVIRONMENT
    "NOTIFY_SOCKET=${CMAKE_CURRENT_BINARY_DIR}/no-listener.sock;WATCHDOG_USEC=1000000")
  add_test(NAME Units.SyscallCheckCatchesDenied
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_syscalls.sh --extra-filter ~@file-system
                   ${PROJECT_SOURCE_DIR}/config/systemd/orbitd.service $<TARGET_FILE:orbitd>
                   --config ${_orbit_cfg} --demo --duration 2
                   --log ${CMAKE_CURRENT_BINARY_DIR}/syscalls_denied.csv)
  set_tests_properties(Units.SyscallCheckCatchesDenied PROPERTIES
                       PASS_REGULAR_EXPRESSION "FAIL: orbitd .* calls .*openat.*SystemCallFilter= denies")
  set_tests_properties(Units.SyscallsAllowed Units.SyscallCheckCatchesDenied PROPERTIES
                       LABELS "packaging;units" TIMEOUT 120)
endif()

# cmake --install from this build tree, staged (DESTDIR + --prefix /usr, the .deb layout) and into
# a private prefix, which must contain every installed file.
add_test(NAME Packaging.InstallTree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
# cpack -G DEB into a scratch directory, then the package's file list, control fields, conffiles
# and maintainer scripts.
add_test(NAME Packaging.DebContents
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})

set_tests_properties(Units.VerifyAndSecurity Units.CheckerCatchesBrokenUnits
                     PROPERTIES LABELS "packaging;units" TIMEOUT 120)
# Both packaging tests run the build tree's install script, which rewrites
# <build>/install_manifest.txt, so they must not run at the same time.
set_tests_properties(Packaging.InstallTree Packaging.DebContents PROPERTIES
                     LABELS packaging TIMEOUT 300 RESOURCE_LOCK orbit_install_tree)
