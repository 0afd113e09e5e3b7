"""Helpers shared by the Python process tests (test/*/..._test.py)."""
import os
import socket
import subprocess
import sys


def functional_config(src, work):
    """config/orbitd.yaml for a functional real-clock run on a shared (and possibly sanitized)
    test machine: loop overruns do not count towards FAULT and the drive watchdog is 1 s (timing is
    what the RtLoop and timing tests check, not these), and the URDF is found from the copy. Returns the copy's path."""
    text = open(os.path.join(src, "config/orbitd.yaml")).read()
    text = text.replace("overrun_fault_count: 5", "overrun_fault_count: 1000")
    # The drive watchdog at 1 s: a loaded machine can hold orbitd off for more than 100 ms.
    text = text.replace("drive_timeout: 0.1", "drive_timeout: 1.0")
    text = text.replace("urdf: youbot.urdf", "urdf: " + os.path.join(src, "config/youbot.urdf"))
    if "overrun_fault_count: 1000" not in text:
        raise RuntimeError("config/orbitd.yaml changed: overrun_fault_count: 5 not found")
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "orbitd.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def run_against_drive_emulator(orbitd_argv, emulator, emulator_args, cwd):
    """orbit-drive-emu on two socketpairs (the arm's bus, the base's), then orbitd_argv plus
    `--can-fds A,B` on the other ends; the emulator is stopped once orbitd has exited. Prints all
    output. Returns (orbitd's CompletedProcess, the emulator's output); a FAIL line and exit 1
    when the emulator does not come up."""
    arm = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    base = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
    emu_fds = [arm[1].fileno(), base[1].fileno()]
    emu = subprocess.Popen(
        [emulator, "--arm-fd", str(emu_fds[0]), "--base-fd", str(emu_fds[1]), "--stats"]
        + emulator_args,
        pass_fds=emu_fds, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # It may name its sensors first, then says it is ready.
    first = []
    for _ in range(5):
        line = emu.stdout.readline().strip()
        first.append(line)
        if line == "orbit-drive-emu: ready" or not line:
            break
    if first[-1] != "orbit-drive-emu: ready":
        emu.kill()
        print("FAIL: the emulator did not start: " + "\n".join(first) + emu.stdout.read())
        sys.exit(1)
    print("\n".join(first))
    arm[1].close()
    base[1].close()
    fds = [arm[0].fileno(), base[0].fileno()]
    try:
        o = subprocess.run(orbitd_argv + ["--can-fds", "%d,%d" % (fds[0], fds[1])],
                           pass_fds=fds, capture_output=True, text=True, timeout=120, cwd=cwd)
    finally:
        arm[0].close()
        base[0].close()
        emu.terminate()
        emu_out = emu.communicate(timeout=10)[0]
    print(o.stdout)
    print(o.stderr)
    print(emu_out)
    return o, emu_out
