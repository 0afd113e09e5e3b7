#!/usr/bin/python3
"""orbitd as a process, as systemd or an operator would run it.

usage: orbitd_process_test.py CHECK ORBITD SOURCE_DIR WORK_DIR
  sigterm, sigint  a real-clock scenario run stopped by the signal: a braking stop, exit 0
  no_privileges    without CAP_SYS_NICE / RLIMIT_RTPRIO: refused, exit 1, the message says what
  timing_run       --timing-run with --report: the JSON report and the summary, and the
                   telemetry log plots with tools/plot_run.py
"""
import csv
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import time


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def privileged():
    # Root, or the limits a systemd unit with LimitRTPRIO/LimitMEMLOCK would give.
    if os.geteuid() == 0:
        return True
    rtprio = resource.getrlimit(resource.RLIMIT_RTPRIO)[0]
    memlock = resource.getrlimit(resource.RLIMIT_MEMLOCK)[0]
    return (rtprio == resource.RLIM_INFINITY or rtprio >= 80) and memlock == resource.RLIM_INFINITY


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(path + ": empty log")
    return rows


U_COLUMNS = ["qd1", "qd2", "qd3", "qd4", "qd5", "vx", "vy", "wz"]


def check_signal_stop(orbitd, src, work, sig):
    log = os.path.join(work, "run.csv")
    cmd = [orbitd, "--config", os.path.join(src, "config/orbitd.yaml"), "--hal", "sim",
           "--scenario", os.path.join(src, "config/scenarios/paper_case1.yaml"), "--log", log]
    if not privileged():
        cmd.append("--no-rt")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # At t = 6 s the operator's sine moves the camera at about 0.076 m/s: a stop has to brake.
    time.sleep(6.0)
    if proc.poll() is not None:
        fail("orbitd ended before the signal: " + proc.stderr.read())
    sent = time.monotonic()
    proc.send_signal(sig)
    try:
        out, err = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        fail("orbitd did not stop within 10 s of the signal")
    took = time.monotonic() - sent
    print(out, err, sep="\n")
    if proc.returncode != 0:
        fail("exit status %d, expected 0" % proc.returncode)
    name = "SIGTERM" if sig == signal.SIGTERM else "SIGINT"
    if name + ": stopping" not in out or "stopped by a signal" not in out:
        fail("stdout does not report the controlled stop")
    rows = read_log(log)
    last = rows[-1]
    if any(float(last[c]) != 0.0 for c in U_COLUMNS):
        fail("the last command is not zero: " + str([last[c] for c in U_COLUMNS]))
    if last["state"] != "idle":
        fail("the last state is %s, expected idle" % last["state"])
    # The stop braked: some cycles with kStopRequested (8) before rest, and no velocity step
    # bigger than the largest acceleration limit of the config times the period (arm 2 rad/s²,
    # base 1 m/s², wz 2 rad/s² → 0.008 per 4 ms cycle; 0.0081 for rounding).
    stopping = [r for r in rows if int(r["stop_reasons"]) & 8]
    if len(stopping) < 3:
        fail("only %d cycles of braking: the robot was not moving, or stopped by a step"
             % len(stopping))
    first = rows.index(stopping[0])
    moving = max(abs(float(rows[first - 1][c])) for c in U_COLUMNS)
    if moving < 0.02:
        fail("the robot was not moving when the signal came (max |u| %.4f)" % moving)
    for a, b in zip(rows[first - 1:], rows[first:]):
        for c in U_COLUMNS:
            if abs(float(b[c]) - float(a[c])) > 0.0081:
                fail("velocity step of %.4f on %s at t=%s" % (float(b[c]) - float(a[c]), c, b["t"]))
    print("PASS: %s → braked over %d cycles from max |u| %.3f, exit 0, %.2f s after the signal"
          % (name, len(stopping), moving, took))


def check_no_privileges(orbitd, src, work):
    cmd = [orbitd, "--config", os.path.join(src, "config/orbitd.yaml"), "--hal", "sim",
           "--timing-run", "1"]
    if os.geteuid() == 0:
        setpriv = shutil.which("setpriv")
        if setpriv is None:
            fail("setpriv (util-linux) is needed to drop root for this test")
        # nobody, without any capability, and with the RT limits at zero.
        cmd = [setpriv, "--reuid=65534", "--regid=65534", "--clear-groups", "--inh-caps=-all",
               "--bounding-set=-all", "--"] + cmd
        def limits():
            resource.setrlimit(resource.RLIMIT_RTPRIO, (0, 0))
            resource.setrlimit(resource.RLIMIT_MEMLOCK, (64 * 1024, 64 * 1024))
        preexec = limits
    elif privileged():
        print("SKIP: this user has RT privileges from its limits; cannot test their absence")
        return
    else:
        preexec = None
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60, preexec_fn=preexec,
                          cwd="/")
    print(proc.stdout, proc.stderr, sep="\n")
    if proc.returncode != 1:
        fail("exit status %d, expected 1" % proc.returncode)
    for words in ["SCHED_FIFO priority 80", "CAP_SYS_NICE", "LimitRTPRIO=80", "mlockall",
                  "CAP_IPC_LOCK", "LimitMEMLOCK=infinity", "--no-rt"]:
        if words not in proc.stderr:
            fail("the refusal does not mention '%s'" % words)
    print("PASS: refused with the missing privileges named")


def check_timing_run(orbitd, src, work):
    report = os.path.join(work, "report.json")
    log = os.path.join(work, "run.csv")
    cmd = [orbitd, "--config", os.path.join(src, "config/orbitd.yaml"), "--hal", "sim",
           "--timing-run", "4", "--report", report, "--log", log]
    rt = privileged()
    if not rt:
        cmd.append("--no-rt")
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    print(proc.stdout, proc.stderr, sep="\n")
    if proc.returncode != 0:
        fail("exit status %d" % proc.returncode)
    for words in ["timing run: 4.0 s", "wake-up latency", "execution", "overruns", "page faults"]:
        if words not in proc.stdout:
            fail("the summary lacks '%s'" % words)
    with open(report) as f:
        r = json.load(f, parse_constant=lambda c: fail("non-finite number " + c))
    setup = r["setup"]
    if setup["period_us"] != 4000.0 or setup["hal"] != "sim":
        fail("setup: " + json.dumps(setup))
    if rt and (setup["policy"] != "SCHED_FIFO" or setup["priority"] != 80 or
               not setup["memory_locked"]):
        fail("not real-time although privileged: " + json.dumps(setup))
    cycles = r["cycles"]
    if cycles < 900:  # 4 s at 250 Hz is 1000 releases, plus the braking stop; overruns skip a few
        fail("only %d cycles" % cycles)
    wl = r["wake_latency_us"]
    if wl["samples"] != cycles or not (wl["min"] <= wl["p50"] <= wl["p99"] <= wl["max"]):
        fail("wake-up latency block inconsistent: " + json.dumps(wl))
    if sum(b["count"] for b in wl["histogram_log2"]) != cycles:
        fail("the log histogram does not hold every cycle")
    for phase in ["sample", "estimate", "control", "supervise", "actuate", "record", "cycle"]:
        if r["execution_us"][phase]["samples"] != cycles:
            fail("execution block of %s incomplete" % phase)
    # A sanitizer's runtime maps its shadow memory lazily: its page faults are its own.
    sanitized = os.environ.get("ORBIT_SANITIZED") == "1"
    if rt and not sanitized and (r["rt_thread"]["minor_faults"] != 0 or
                                 r["rt_thread"]["major_faults"] != 0):
        fail("page faults on the RT thread after start: " + json.dumps(r["rt_thread"]))
    rows = read_log(log)
    if len(rows) != cycles:
        fail("the telemetry log has %d rows for %d cycles" % (len(rows), cycles))
    plots = os.path.join(work, "plots")
    subprocess.run(["/usr/bin/python3", os.path.join(src, "tools/plot_run.py"), log, plots],
                   check=True, timeout=120)
    for png in ["distance.png", "view_error.png", "velocities.png"]:
        if not os.path.isfile(os.path.join(plots, png)):
            fail("plot_run.py made no " + png + " from the telemetry log")
    print("PASS: %d cycles, wake-up p50 %.1f µs, control p99 %.1f µs, %d page faults"
          % (cycles, wl["p50"], r["execution_us"]["control"]["p99"],
             r["rt_thread"]["minor_faults"] + r["rt_thread"]["major_faults"]))


def main():
    if len(sys.argv) != 5:
        print(__doc__)
        sys.exit(2)
    check, orbitd, src, work = sys.argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    os.chmod(work, 0o777)
    if check == "sigterm":
        check_signal_stop(orbitd, src, work, signal.SIGTERM)
    elif check == "sigint":
        check_signal_stop(orbitd, src, work, signal.SIGINT)
    elif check == "no_privileges":
        check_no_privileges(orbitd, src, work)
    elif check == "timing_run":
        check_timing_run(orbitd, src, work)
    else:
        print(__doc__)
        sys.exit(2)


if __name__ == "__main__":
    main()
