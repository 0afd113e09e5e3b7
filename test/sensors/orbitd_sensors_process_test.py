#!/usr/bin/python3
"""orbitd with every device over its real protocol, against the emulated robot: the drives over
TMCL on two socketpairs, the base laser over SCIP 2.0 on a pseudo-terminal, the wrist depth as
orbit-depthd's datagrams on a Unix socket -- all three from orbit-drive-emu, which moves the
emulated robot and ray-casts and renders the scenario's scene at its true pose. orbitd's
in-process simulator then carries nothing the controller sees.

usage: orbitd_sensors_process_test.py CHECK ORBITD EMULATOR SOURCE_DIR WORK_DIR
CHECK: paper | scip_garbage | scip_stall | scip_unplug | depth_stop
"""
import csv
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../support/python"))
import orbit_testing  # noqa: E402

STOP_RANGE = 1 << 1        # firmware/include/orbit/fw/supervisor.hpp StopReason
STOP_OBJECT_LOST = 1 << 5
SCENARIO = "config/scenarios/estimated_pivot.yaml"
ARM_Q = "2.967,1.833,-1.326,1.876,2.923"  # the scenario's robot.arm: the emulated arm starts there


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(orbitd, emulator, src, work, seconds, emulator_args):
    """The emulator with its sensors, then orbitd on the other ends for `seconds`; returns
    (orbitd's CompletedProcess, the log rows, the emulator's output)."""
    os.makedirs(work, exist_ok=True)
    scip_link = os.path.join(work, "scip")
    depth_socket = os.path.join(work, "depth.sock")
    log = os.path.join(work, "run.csv")
    config = orbit_testing.functional_config(src, work)
    o, emu_out = orbit_testing.run_against_drive_emulator(
        [orbitd, "--config", config, "--hal", "can",
         "--scanner", "scip:" + scip_link, "--wrist", "depthd:" + depth_socket,
         "--scenario", os.path.join(src, SCENARIO), "--timing-run", str(seconds), "--no-rt",
         "--log", log],
        emulator,
        ["--config", config, "--scenario", os.path.join(src, SCENARIO), "--q", ARM_Q,
         "--scip-link", scip_link, "--depth-socket", depth_socket] + emulator_args,
        work)
    if o.returncode != 0:
        fail("orbitd exited %d" % o.returncode)
    with open(log, newline="") as f:
        rows = list(csv.DictReader(f))
    return o, rows, emu_out


def num(r, k):
    return float(r[k])


def first_found(rows):
    for i, r in enumerate(rows):
        if r["object_lost"] == "0":
            return i
    fail("the object was never found (no confident depth frame reached orbitd)")


def summary_count(stdout, line_start, word):
    """The count next to `word` ("word N" or "N word") on orbitd's summary line that starts with
    line_start."""
    for line in stdout.splitlines():
        if line.startswith(line_start):
            m = re.search(r"\b%s (\d+)" % word, line) or re.search(r"(\d+) %s\b" % word, line)
            if m:
                return int(m.group(1))
    fail("no '%s' count in orbitd's '%s' line" % (word, line_start))


def check_paper(orbitd, emulator, src, work):
    """The acceptance of ScenarioAcceptance.EstimatedPivotOrbitsTheSeenSurface, from the log of
    the run with every device emulated."""
    seconds = 12
    o, rows, _ = run(orbitd, emulator, src, work, seconds, [])
    i0 = first_found(rows)
    t0 = num(rows[i0], "t")
    if t0 > 0.3:
        fail("the object was first found at t=%.3f s (depth frames at 30 Hz)" % t0)
    steps = [num(rows[i], "t") for i in range(1, len(rows))
             if abs(num(rows[i], "r_d") - num(rows[i - 1], "r_d")) > 1e-3]
    worst_r = worst_view = worst_face = 0.0
    sq = amp = 0.0
    tracked = 0
    for r in rows[i0:]:
        t = num(r, "t")
        if r["state"] not in ("teleop_orbit",):
            continue
        if r["object_lost"] != "0":
            fail("object lost at t=%.3f s" % t)
        if num(r, "altitude") < num(r, "z_min") or num(r, "obstacle_dist") < num(r, "r_r"):
            fail("a safety bound was crossed at t=%.3f s" % t)
        worst_face = max(worst_face, abs(num(r, "pivot_x") - 0.9))
        if not any(s <= t <= s + 1.5 for s in steps):
            worst_r = max(worst_r, abs(num(r, "r") - num(r, "r_d")))
        if t >= 2.0:
            worst_view = max(worst_view, num(r, "view_err"))
            cy, cz = num(r, "cmd_vy"), num(r, "cmd_vz")
            amp = max(amp, abs(cy), abs(cz))
            sq += (num(r, "ee_vy") - cy) ** 2 + (num(r, "ee_vz") - cz) ** 2
            tracked += 1
    rms = math.sqrt(sq / tracked) if tracked else float("inf")
    scans = summary_count(o.stdout, "base scanner", "scans")
    accepted = summary_count(o.stdout, "wrist depth", "accepted")
    points = max(int(r["obstacle_points"]) for r in rows)
    print("found at t=%.3f s; |r - r_d| <= %.4f m, view <= %.3f deg, pivot off the face <= %.4f m, "
          "velocity RMS %.4f of amplitude %.3f m/s; %d scans, %d depth packets accepted, up to %d "
          "obstacle points" % (t0, worst_r, math.degrees(worst_view), worst_face, rms, amp, scans,
                               accepted, points))
    if worst_r > 0.02 or worst_view > math.radians(2.0) or worst_face > 0.01:
        fail("the orbit about the estimated pivot missed the simulator's acceptance")
    if amp <= 0.0 or rms > 0.10 * amp:
        fail("the operator's velocity was not tracked")
    # 10 Hz scans and 30 Hz frames over the run (with room for start-up and a loaded machine).
    if scans < 6 * seconds or accepted < 20 * seconds or points == 0:
        fail("too few sensor readings reached the cycle")


def expect_stop_and_resume(rows, t_from, t_to, resume):
    """A range stop (kStopRange) between t_from and t_to and, if resume, teleop again after."""
    stopped = [r for r in rows if t_from <= num(r, "t") <= t_to
               and int(r["stop_reasons"]) & STOP_RANGE]
    if not stopped:
        fail("no range-sensor stop between t=%.1f and %.1f s" % (t_from, t_to))
    t_stop = num(stopped[0], "t")
    later = [r for r in rows if num(r, "t") > t_stop]
    at_rest = [r for r in later if r["state"] == "idle"]
    if not at_rest:
        fail("the robot did not come to rest after the stop at t=%.3f" % t_stop)
    if resume:
        back = [r for r in later if r["state"] == "teleop_orbit" and num(r, "t") > t_to]
        if not back:
            fail("teleop did not resume after the sensor came back")
        print("stop at t=%.3f s, at rest at t=%.3f s, orbiting again at t=%.3f s"
              % (t_stop, num(at_rest[0], "t"), num(back[0], "t")))
    else:
        if later[-1]["state"] == "teleop_orbit":
            fail("orbiting without the sensor")
        print("stop at t=%.3f s, at rest at t=%.3f s, stays stopped"
              % (t_stop, num(at_rest[0], "t")))


def check_scip_garbage(orbitd, emulator, src, work):
    """Checksum errors (one line in 1000, about one scan in 30) and truncated scans (one in 20):
    rejected and counted; the good scans around them keep the robot going. (Two bad scans in a
    row are a 0.3 s gap at 10 Hz, which is the range timeout: the robot then stops, rightly.)"""
    o, rows, _ = run(orbitd, emulator, src, work, 6,
                     ["--scip-checksum-every", "1000", "--scip-truncate-every", "20"])
    i0 = first_found(rows)
    if any(int(r["stop_reasons"]) & STOP_RANGE for r in rows[i0:]):
        fail("a scanner with some bad lines must not stop the robot")
    checksum = summary_count(o.stdout, "base scanner", "checksum")
    truncated = summary_count(o.stdout, "base scanner", "truncated")
    scans = summary_count(o.stdout, "base scanner", "scans")
    print("scans %d, checksum errors %d, truncated %d" % (scans, checksum, truncated))
    if checksum == 0 or truncated == 0 or scans < 40:
        fail("the injected faults were not seen, or no good scan got through")


def check_scip_stall(orbitd, emulator, src, work):
    _, rows, _ = run(orbitd, emulator, src, work, 7,
                     ["--scip-stall-at", "2.5", "--scip-stall-for", "1.5"])
    expect_stop_and_resume(rows, 2.0, 4.5, True)


def check_scip_unplug(orbitd, emulator, src, work):
    o, rows, _ = run(orbitd, emulator, src, work, 8,
                     ["--scip-unplug-at", "2.5", "--scip-replug-after", "1.5"])
    expect_stop_and_resume(rows, 2.0, 4.5, True)
    if summary_count(o.stdout, "base scanner", "unplugs") < 1:
        fail("the unplug was not counted")


def check_depth_stop(orbitd, emulator, src, work):
    _, rows, _ = run(orbitd, emulator, src, work, 5, ["--depth-stop-at", "2.5"])
    expect_stop_and_resume(rows, 2.0, 3.5, False)


def main():
    if len(sys.argv) != 6:
        print(__doc__)
        sys.exit(2)
    check, orbitd, emulator, src, work = sys.argv[1:]
    {"paper": check_paper, "scip_garbage": check_scip_garbage, "scip_stall": check_scip_stall,
     "scip_unplug": check_scip_unplug, "depth_stop": check_depth_stop}[check](
        orbitd, emulator, src, work)
    print("PASS " + check)


if __name__ == "__main__":
    main()
