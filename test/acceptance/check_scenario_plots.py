#!/usr/bin/python3
"""CTest check of a scenario run's figures: usage check_scenario_plots.py PLOT_RUN LOG OUTDIR.

Runs tools/plot_run.py on an orbitd scenario log and checks that the paper's figure set was
written as PNGs and that metrics.json's orbit figures of merit agree with the log recomputed here.
"""

import csv
import json
import math
import os
import subprocess
import sys

PAPER_FIGURES = ["input.png", "distance.png", "view_error.png", "roll.png", "altitude.png",
                 "obstacle.png", "velocities.png"]


def fail(msg):
    print(f"check_scenario_plots: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def main(plot_run, log, outdir):
    r = subprocess.run([sys.executable, plot_run, log, outdir], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"plot_run exited {r.returncode}: {r.stderr}")
    for name in PAPER_FIGURES:
        path = os.path.join(outdir, name)
        if not os.path.isfile(path):
            fail(f"{name} not written")
        with open(path, "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                fail(f"{name} is not a PNG")
    with open(os.path.join(outdir, "metrics.json")) as f:
        orbit = json.load(f)["orbit"]
    with open(log, newline="") as f:
        rows = list(csv.DictReader(f))
    view = max(float(r["view_err"]) for r in rows if float(r["t"]) >= 2.0) * 180.0 / math.pi
    if abs(orbit["max_view_error_deg_after_2s"] - view) > 1e-9:
        fail(f"max view error {orbit['max_view_error_deg_after_2s']} != {view}")
    margin = min(float(r["obstacle_dist"]) - float(r["r_r"]) for r in rows)
    if abs(orbit["min_obstacle_margin"] - margin) > 1e-12:
        fail(f"min obstacle margin {orbit['min_obstacle_margin']} != {margin}")
    print("check_scenario_plots: ok")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        fail(__doc__.strip())
    main(*sys.argv[1:])
