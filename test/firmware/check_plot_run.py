#!/usr/bin/python3
"""CTest check of tools/plot_run.py on a demo log: usage check_plot_run.py PLOT_RUN LOG OUTDIR DURATION.

Runs the plotter, then checks that every promised PNG exists and is a PNG of sensible size, that
metrics.json agrees with the log (rows, duration, max joint speed recomputed here from the CSV),
and that a missing and an empty log are refused with exit 1 and a message.
"""

import csv
import json
import math
import os
import subprocess
import sys
import tempfile

PLOTS = ["joint_angles.png", "joint_velocities.png", "base_path.png", "base_velocities.png",
         "camera_height.png", "ranges.png"]


def fail(msg):
    print(f"check_plot_run: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def main(plot_run, log, outdir, duration):
    r = subprocess.run([sys.executable, plot_run, log, outdir], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"plot_run exited {r.returncode}: {r.stderr}")
    for name in PLOTS:
        path = os.path.join(outdir, name)
        if not os.path.isfile(path):
            fail(f"{name} not written")
        with open(path, "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                fail(f"{name} is not a PNG")
        if os.path.getsize(path) < 10000:
            fail(f"{name} is suspiciously small ({os.path.getsize(path)} bytes)")
    with open(os.path.join(outdir, "metrics.json")) as f:
        m = json.load(f)
    with open(log, newline="") as f:
        rows = list(csv.DictReader(f))
    if m["rows"] != len(rows):
        fail(f"metrics rows {m['rows']} != {len(rows)}")
    if abs(m["duration"] - duration) > 1e-9:
        fail(f"metrics duration {m['duration']} != {duration}")
    speed = max(abs(float(r[f"qd{i}"])) for r in rows for i in range(1, 6))
    if abs(m["max_joint_speed"] - speed) > 1e-12:
        fail(f"max_joint_speed {m['max_joint_speed']} != {speed}")
    if sorted(m["plots"]) != sorted(PLOTS):
        fail(f"plots {m['plots']} skipped {m['skipped']}")

    # Refusals: a missing file and an empty file.
    with tempfile.TemporaryDirectory() as tmp:
        missing = os.path.join(tmp, "absent.csv")
        empty = os.path.join(tmp, "empty.csv")
        open(empty, "w").close()
        for path, phrase in ((missing, "no such file"), (empty, "empty file")):
            r = subprocess.run([sys.executable, plot_run, path, os.path.join(tmp, "out")],
                               capture_output=True, text=True)
            if r.returncode != 1 or phrase not in r.stderr:
                fail(f"{path}: exit {r.returncode}, stderr {r.stderr!r}; expected 1 and '{phrase}'")
    # Extra columns are ignored (later issues add many).
    with tempfile.TemporaryDirectory() as tmp:
        wide = os.path.join(tmp, "wide.csv")
        with open(log) as src, open(wide, "w") as dst:
            for n, line in enumerate(src):
                dst.write(line.rstrip("\n") + (",qp_iterations\n" if n == 0 else ",3\n"))
        r = subprocess.run([sys.executable, plot_run, wide, os.path.join(tmp, "out")],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"log with an extra column refused: {r.stderr}")
    print(f"check_plot_run: ok ({len(rows)} rows, max joint speed {speed:.4f} rad/s)")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        fail(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]))
