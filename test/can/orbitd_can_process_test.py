#!/usr/bin/python3
"""orbitd --hal can against orbit-drive-emu, both as processes, over two socketpairs (the arm's
bus and the base's): the paper's first orbit case on the CAN HAL, and each drive fault the
supervisor must turn into FAULT (DESIGN §5) when it comes over the bus.

usage: orbitd_can_process_test.py CHECK ORBITD EMULATOR SOURCE_DIR WORK_DIR
CHECK: paper | no_reply | drive_flag | bus_off | calibrate
"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../support/python"))
import orbit_testing  # noqa: E402

FAULT_DRIVE = 1          # firmware/include/orbit/fw/supervisor.hpp FaultCause
FAULT_FEEDBACK_LOST = 2
DRIVE_OVER_TEMPERATURE = 1 << 3  # hal/include/orbit/hal/status.hpp DriveFault
DRIVE_BUS = 1 << 9
EXIT_FAULT = 3  # orbitd: a real-clock run that ended in FAULT


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)



def run(orbitd, emulator, src, work, orbitd_args, emulator_args, seconds=None):
    """Starts the emulator on two socketpairs, runs orbitd on the other ends; returns
    (orbitd's CompletedProcess, the emulator's output)."""
    os.makedirs(work, exist_ok=True)
    return orbit_testing.run_against_drive_emulator(
        [orbitd, "--config", orbit_testing.functional_config(src, work), "--hal", "can"]
        + orbitd_args, emulator, emulator_args, work)


def read_log(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def timing_run(orbitd, emulator, src, work, emulator_args, seconds, exit_status=0):
    log = os.path.join(work, "run.csv")
    report = os.path.join(work, "timing.json")
    o, emu_out = run(orbitd, emulator, src, work,
                     ["--scenario", os.path.join(src, "config/scenarios/paper_case1.yaml"),
                      "--timing-run", str(seconds), "--no-rt", "--log", log, "--report", report],
                     emulator_args)
    if o.returncode != exit_status:
        fail("orbitd exited %d, expected %d" % (o.returncode, exit_status))
    return o, read_log(log), json.load(open(report)), emu_out


def check_paper(orbitd, emulator, src, work):
    o, rows, report, emu_out = timing_run(orbitd, emulator, src, work, [], 6)
    if len(rows) < 1400:
        fail("only %d log rows for 6 s at 4 ms" % len(rows))
    states = {r["state"] for r in rows}
    if "teleop_orbit" not in states or "fault" in states:
        fail("states %s: expected teleop_orbit and no fault" % states)
    if rows[-1]["state"] != "idle" or any(float(rows[-1][q]) != 0.0 for q in
                                          ("qd1", "qd2", "qd3", "qd4", "qd5", "vx", "vy", "wz")):
        fail("the run must end idle with u = 0")
    for r in rows:
        for k in ("qd1", "q1", "x", "r", "view_err"):
            if not math.isfinite(float(r[k])):
                fail("non-finite %s at t=%s" % (k, r["t"]))
    # The orbit task as on the simulator: the object centred to < 1 deg after 2 s, the distance
    # held to r_d within 2 cm (measured: 0.33 deg and 4 mm), and the arm really moved.
    late = [r for r in rows if float(r["t"]) > 2.0 and r["state"] == "teleop_orbit"]
    worst_view = max(abs(float(r["view_err"])) for r in late)
    worst_r = max(abs(float(r["r"]) - float(r["r_d"])) for r in late)
    moved = max(float(r["q2"]) for r in rows) - min(float(r["q2"]) for r in rows)
    print("view error after 2 s <= %.3f deg, |r - r_d| <= %.4f m, q2 range %.3f rad"
          % (math.degrees(worst_view), worst_r, moved))
    if math.degrees(worst_view) > 1.0 or worst_r > 0.02 or moved < 0.05:
        fail("the orbit task was not held over the CAN HAL")
    missed = max(int(r["arm_feedback_missed"]) + int(r["base_feedback_missed"]) for r in rows)
    sample = report["execution_us"]["sample"]
    actuate = report["execution_us"]["actuate"]
    print("CAN I/O per cycle: sample (both feedback reads) p50 %.0f p99 %.0f us, actuate (both "
          "setpoint writes) p50 %.0f p99 %.0f us; feedback missed in %d cycles"
          % (sample["p50"], sample["p99"], actuate["p50"], actuate["p99"], missed))
    if "can fd" not in o.stdout or "bus-off 0" not in o.stdout:
        fail("no CAN counters in orbitd's summary")


def expect_fault(rows, cause, drive_bits, what):
    faulted = [r for r in rows if r["state"] == "fault"]
    if not faulted:
        fail(what + ": the supervisor never faulted")
    first = faulted[0]
    t = float(first["t"])
    # The fault is injected 1 s after the emulator's start, which precedes orbitd's t = 0 by
    # orbitd's start-up (0.1 s here, more under the sanitizers): up to 1 s, and after enough
    # cycles of normal teleoperation to show it was not there from the start.
    orbiting = [r for r in rows if r["state"] == "teleop_orbit" and float(r["t"]) < t]
    if len(orbiting) < 50 or not t < 1.6:
        fail(what + ": faulted at t=%.3f s after %d cycles of teleoperation; expected after 50 "
             "and within 0.6 s of the injection" % (t, len(orbiting)))
    if int(first["fault_causes"]) & cause == 0:
        fail(what + ": fault causes %s lack %d" % (first["fault_causes"], cause))
    if drive_bits and int(faulted[-1]["drive_faults"]) & drive_bits == 0:
        fail(what + ": drive faults %s lack %d" % (faulted[-1]["drive_faults"], drive_bits))
    after = [r for r in faulted if float(r["t"]) > t]
    if any(float(r[q]) != 0.0 for r in after for q in ("qd1", "qd2", "vx", "wz")):
        fail(what + ": the command is not zero in FAULT")
    print("%s: FAULT at t=%.3f s, causes %s, drive faults %s" %
          (what, t, first["fault_causes"], faulted[-1]["drive_faults"]))


def check_no_reply(orbitd, emulator, src, work):
    _, rows, _, _ = timing_run(orbitd, emulator, src, work, ["--no-reply", "7@1"], 2.5, EXIT_FAULT)
    expect_fault(rows, FAULT_FEEDBACK_LOST, 0, "joint 3 silent")


def check_drive_flag(orbitd, emulator, src, work):
    _, rows, _, _ = timing_run(orbitd, emulator, src, work, ["--flags", "3:8@1"], 2.5, EXIT_FAULT)
    expect_fault(rows, FAULT_DRIVE, DRIVE_OVER_TEMPERATURE, "wheel LB over-temperature")


def check_bus_off(orbitd, emulator, src, work):
    _, rows, _, _ = timing_run(orbitd, emulator, src, work, ["--bus-off", "arm@1"], 2.5, EXIT_FAULT)
    expect_fault(rows, FAULT_DRIVE, DRIVE_BUS, "arm bus off")


def check_calibrate(orbitd, emulator, src, work):
    o, emu_out = run(orbitd, emulator, src, work, ["--calibrate-arm"],
                     ["--uncalibrated", "--q", "0.05,0.05,-0.05,0.05,0.15"])
    if o.returncode != 0 or "all joints calibrated" not in o.stdout:
        fail("calibration failed (exit %d)" % o.returncode)
    if o.stdout.count("encoder zeroed") != 5:
        fail("expected 5 joints zeroed")


def main():
    if len(sys.argv) != 6:
        print(__doc__)
        sys.exit(2)
    check, orbitd, emulator, src, work = sys.argv[1:]
    {"paper": check_paper, "no_reply": check_no_reply, "drive_flag": check_drive_flag,
     "bus_off": check_bus_off, "calibrate": check_calibrate}[check](orbitd, emulator, src, work)
    print("PASS " + check)


if __name__ == "__main__":
    main()
