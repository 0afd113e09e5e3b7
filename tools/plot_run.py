#!/usr/bin/python3
"""Plots an orbitd run log (CSV, one row per control cycle) and writes a metrics summary.

usage: /usr/bin/python3 tools/plot_run.py LOG.csv OUTDIR

Columns are found by header name, so logs with more columns (later issues add many) still work;
a plot whose columns are absent is skipped and listed in metrics.json under "skipped".
Scenario logs (orbitd --scenario) give the paper's figure set (Baberg et al., ICRA 2016,
Figs. 5-18): input.png, distance.png, view_error.png, roll.png, altitude.png, obstacle.png,
velocities.png; demo logs give joint_angles, joint_velocities, base_path, base_velocities,
camera_height and ranges. Both write OUTDIR/metrics.json (for scenario logs with the acceptance
figures of merit under "orbit"). Exit status: 0 success, 1 unreadable or empty log, 2 bad arguments.
"""

import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)

JOINTS = 5


class LogError(Exception):
    pass


def read_log(path):
    """Returns {column name: [float, ...]} in file order. Non-numeric cells become NaN."""
    if not os.path.isfile(path):
        raise LogError(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or not any(cell.strip() for cell in rows[0]):
        raise LogError(f"{path}: empty file (no header)")
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header):
        raise LogError(f"{path}:1: duplicate column names in the header")
    data = rows[1:]
    if not data:
        raise LogError(f"{path}: header only, no data rows")
    cols = {h: [] for h in header}
    for n, row in enumerate(data, start=2):
        if len(row) != len(header):
            raise LogError(f"{path}:{n}: {len(row)} cells, the header has {len(header)}")
        for h, cell in zip(header, row):
            try:
                cols[h].append(float(cell))
            except ValueError:
                cols[h].append(math.nan)
    if "t" not in cols:
        raise LogError(f"{path}:1: no 't' column")
    return cols


def finite(values):
    return [v for v in values if math.isfinite(v)]


def have(cols, names):
    return all(n in cols for n in names)


def save(fig, outdir, name, written):
    path = os.path.join(outdir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(name)


def plot_joint_angles(cols, outdir, written):
    names = [f"q{i}" for i in range(1, JOINTS + 1)]
    if not have(cols, names):
        return False
    fig, axes = plt.subplots(JOINTS, 1, figsize=(9, 10), sharex=True)
    for i, ax in enumerate(axes, start=1):
        ax.plot(cols["t"], cols[f"q{i}"], label=f"q{i} measured")
        if f"q_ref{i}" in cols:
            ax.plot(cols["t"], cols[f"q_ref{i}"], "--", label=f"q{i} reference")
        ax.set_ylabel(f"q{i} [rad]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Arm joint angles")
    axes[-1].set_xlabel("t [s]")
    save(fig, outdir, "joint_angles.png", written)
    return True


def plot_joint_velocities(cols, outdir, written):
    names = [f"qd{i}" for i in range(1, JOINTS + 1)]
    if not have(cols, names):
        return False
    fig, axes = plt.subplots(JOINTS, 1, figsize=(9, 10), sharex=True)
    for i, ax in enumerate(axes, start=1):
        if f"qd_cmd{i}" in cols:
            ax.plot(cols["t"], cols[f"qd_cmd{i}"], label="commanded")
        ax.plot(cols["t"], cols[f"qd{i}"], "--", label="measured")
        ax.set_ylabel(f"qd{i} [rad/s]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Arm joint velocities: commanded vs measured")
    axes[-1].set_xlabel("t [s]")
    save(fig, outdir, "joint_velocities.png", written)
    return True


def plot_base_path(cols, outdir, written):
    if not have(cols, ["base_x", "base_y"]) and have(cols, ["x", "y"]):
        cols = dict(cols, base_x=cols["x"], base_y=cols["y"])  # scenario logs name them x, y
    if not have(cols, ["base_x", "base_y"]):
        return False
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(cols["base_x"], cols["base_y"], label="base_link")
    ax.plot(cols["base_x"][:1], cols["base_y"][:1], "go", label="start")
    ax.plot(cols["base_x"][-1:], cols["base_y"][-1:], "rs", label="end")
    if have(cols, ["cam_x", "cam_y"]):
        ax.plot(cols["cam_x"], cols["cam_y"], alpha=0.6, label="wrist camera")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Base path (world x-y)")
    save(fig, outdir, "base_path.png", written)
    return True


def plot_base_velocities(cols, outdir, written):
    axes_names = [("base_vx", "vx [m/s]"), ("base_vy", "vy [m/s]"), ("base_wz", "wz [rad/s]")]
    if not have(cols, [n for n, _ in axes_names]):
        return False
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for ax, (name, label) in zip(axes, axes_names):
        if f"{name}_cmd" in cols:
            ax.plot(cols["t"], cols[f"{name}_cmd"], label="commanded")
        ax.plot(cols["t"], cols[name], "--", label="measured")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title("Base twist (base frame)")
    axes[-1].set_xlabel("t [s]")
    save(fig, outdir, "base_velocities.png", written)
    return True


def plot_camera_height(cols, outdir, written):
    if "cam_z" not in cols:
        return False
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(cols["t"], cols["cam_z"])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("camera z [m]")
    ax.grid(True, alpha=0.3)
    ax.set_title("Wrist camera height above the floor")
    save(fig, outdir, "camera_height.png", written)
    return True


def plot_ranges(cols, outdir, written):
    present = [n for n in ("wrist_depth", "scan_min") if n in cols]
    if not present:
        return False
    labels = {"wrist_depth": "wrist depth (optical axis)", "scan_min": "scanner, nearest return"}
    fig, ax = plt.subplots(figsize=(9, 4))
    for n in present:
        ax.plot(cols["t"], cols[n], label=labels[n])  # NaN (no return) leaves a gap
    ax.set_xlabel("t [s]")
    ax.set_ylabel("range [m]")
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Range sensors (gaps: no valid return)")
    save(fig, outdir, "ranges.png", written)
    return True


def time_plot(cols, outdir, written, name, title, ylabel, series, bounds=()):
    """One figure of several columns against t; series: (column, label, scale); bounds likewise,
    drawn dashed (a limit or a desired value)."""
    if not have(cols, [c for c, _, _ in series]):
        return False
    fig, ax = plt.subplots(figsize=(9, 4))
    for c, label, scale in series:
        ax.plot(cols["t"], [scale * v for v in cols[c]], label=label)
    for c, label, scale in bounds:
        if c in cols:
            ax.plot(cols["t"], [scale * v for v in cols[c]], "--", label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title)
    save(fig, outdir, name, written)
    return True


DEG = 180.0 / math.pi


def plot_input(cols, outdir, written):  # paper Figs. 5, 6
    return time_plot(cols, outdir, written, "input.png",
                     "Operator input and the sensor's velocity in {e}", "velocity [m/s]",
                     [("cmd_vy", "commanded v_y", 1.0), ("cmd_vz", "commanded v_z", 1.0),
                      ("ee_vy", "sensor v_y", 1.0), ("ee_vz", "sensor v_z", 1.0)])


def plot_distance(cols, outdir, written):  # Figs. 7, 8
    return time_plot(cols, outdir, written, "distance.png",
                     "Distance sensor - object: r(t) and the desired r_d", "distance [m]",
                     [("r", "r(t)", 1.0)], [("r_d", "r_d", 1.0)])


def plot_view_error(cols, outdir, written):  # Figs. 9, 10
    return time_plot(cols, outdir, written, "view_error.png",
                     "View error: optical axis vs line to the object", "angle [deg]",
                     [("view_err", "view error", DEG)])


def plot_roll(cols, outdir, written):  # Figs. 11, 12
    return time_plot(cols, outdir, written, "roll.png",
                     "Roll about the line of sight: e_z^b . e_y^e", "f3 [-]",
                     [("roll_err", "roll error", 1.0)])


def plot_altitude(cols, outdir, written):  # Figs. 13, 14
    series = [("altitude", "sensor altitude h(t)", 1.0)]
    if "min_point_altitude" in cols:
        series.append(("min_point_altitude", "lowest guarded point", 1.0))
    return time_plot(cols, outdir, written, "altitude.png", "Altitude above the floor",
                     "height [m]", series, [("z_min", "z_min", 1.0)])


def plot_obstacle(cols, outdir, written):  # Figs. 15, 16
    return time_plot(cols, outdir, written, "obstacle.png",
                     "Base footprint to the nearest obstacle", "distance [m]",
                     [("obstacle_dist", "g(t)", 1.0)], [("r_r", "r_r", 1.0)])


def plot_velocities(cols, outdir, written):  # Figs. 17, 18
    names = [f"qd{i}" for i in range(1, JOINTS + 1)] + ["vx", "vy", "wz"]
    if not have(cols, names):
        return False
    fig, ax = plt.subplots(figsize=(9, 5))
    for n in names:
        ax.plot(cols["t"], cols[n], label=n)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("[rad/s], [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8, ncol=4)
    ax.set_title("Commanded joint and base velocities u")
    save(fig, outdir, "velocities.png", written)
    return True


def orbit_metrics(cols):
    """The acceptance figures of merit of a scenario log (issue 4)."""
    if not have(cols, ["r", "r_d", "view_err", "roll_err", "cmd_vy", "cmd_vz", "ee_vy", "ee_vz"]):
        return None
    t, r, rd = cols["t"], cols["r"], cols["r_d"]
    steps = [t[k] for k in range(1, len(t)) if abs(rd[k] - rd[k - 1]) > 1e-3]
    settled = [abs(a - b) for tk, a, b in zip(t, r, rd) if not any(0 <= tk - s <= 1.5 for s in steps)]
    amp = max([abs(v) for v in cols["cmd_vy"] + cols["cmd_vz"]] + [0.0])
    err2 = [(a - b) ** 2 + (c - d) ** 2 for tk, a, b, c, d in
            zip(t, cols["ee_vy"], cols["cmd_vy"], cols["ee_vz"], cols["cmd_vz"]) if tk >= 2.0]
    m = {
        "r_d_steps_at": steps,
        "max_distance_error_outside_steps": max(settled) if settled else None,
        "initial_view_error_deg": cols["view_err"][0] * DEG,
        "max_view_error_deg_after_2s": max([v * DEG for tk, v in zip(t, cols["view_err"]) if tk >= 2.0] or [0.0]),
        "max_abs_roll_after_1s": max([abs(v) for tk, v in zip(t, cols["roll_err"]) if tk >= 1.0] or [0.0]),
        "command_amplitude": amp,
        "tracking_rms_after_2s": math.sqrt(sum(err2) / len(err2)) if err2 else None,
    }
    if amp > 0 and m["tracking_rms_after_2s"] is not None:
        m["tracking_rms_percent_of_amplitude"] = 100.0 * m["tracking_rms_after_2s"] / amp
    if have(cols, ["altitude", "z_min"]):
        m["min_altitude_margin"] = min(a - z for a, z in zip(cols["altitude"], cols["z_min"]))
    if have(cols, ["obstacle_dist", "r_r"]):
        m["min_obstacle_margin"] = min(g - rr for g, rr in zip(cols["obstacle_dist"], cols["r_r"]))
    if "qp_iter" in cols:
        m["max_qp_iterations"] = max(finite(cols["qp_iter"]))
    return m


def max_abs(values):
    v = finite(values)
    return max(abs(x) for x in v) if v else None


def metrics(cols):
    t = cols["t"]
    m = {"rows": len(t), "t_start": t[0], "t_end": t[-1]}
    m["period"] = (t[-1] - t[0]) / (len(t) - 1) if len(t) > 1 else None
    m["duration"] = (t[-1] - t[0]) + (m["period"] or 0.0)
    qd = [f"qd{i}" for i in range(1, JOINTS + 1)]
    if have(cols, qd):
        per_joint = [max_abs(cols[n]) for n in qd]
        m["max_joint_speed_per_joint"] = per_joint
        m["max_joint_speed"] = max(v for v in per_joint if v is not None)
    cmd = [f"qd_cmd{i}" for i in range(1, JOINTS + 1)]
    if have(cols, cmd + qd):
        m["max_velocity_tracking_error"] = max(
            max_abs([a - b for a, b in zip(cols[c], cols[q])]) for c, q in zip(cmd, qd)
        )
    qs = [f"q{i}" for i in range(1, JOINTS + 1)]
    if have(cols, qs):
        m["joint_range"] = [[min(finite(cols[n])), max(finite(cols[n]))] for n in qs]
    if have(cols, ["base_x", "base_y"]):
        x, y = cols["base_x"], cols["base_y"]
        m["base_path_length"] = sum(math.hypot(x[k + 1] - x[k], y[k + 1] - y[k]) for k in range(len(x) - 1))
        m["base_final_pose"] = [x[-1], y[-1], cols["base_theta"][-1] if "base_theta" in cols else None]
    for n in ("base_vx", "base_vy", "base_wz"):
        if n in cols:
            m[f"max_abs_{n}"] = max_abs(cols[n])
    if "cam_z" in cols:
        z = finite(cols["cam_z"])
        m["camera_z_min"], m["camera_z_max"] = min(z), max(z)
    orbit = orbit_metrics(cols)
    if orbit is not None:
        m["orbit"] = orbit
    for n in ("wrist_depth", "scan_min"):
        if n in cols:
            v = finite(cols[n])
            m[f"{n}_min"] = min(v) if v else None
            m[f"{n}_valid_fraction"] = len(v) / len(cols[n])
    m["non_finite_cells"] = {
        h: sum(1 for v in vals if not math.isfinite(v))
        for h, vals in cols.items()
        if any(not math.isfinite(v) for v in vals) and any(math.isfinite(v) for v in vals)  # text columns aside
    }
    return m


def json_safe(v):
    """NaN/Inf have no JSON spelling: they become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    return v


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    log_path, outdir = argv[1], argv[2]
    try:
        cols = read_log(log_path)
    except LogError as e:
        print(f"plot_run: {e}", file=sys.stderr)
        return 1
    os.makedirs(outdir, exist_ok=True)
    written, skipped = [], []
    plots = (plot_input, plot_distance, plot_view_error, plot_roll, plot_altitude, plot_obstacle,
             plot_velocities, plot_joint_angles, plot_joint_velocities, plot_base_path,
             plot_base_velocities, plot_camera_height, plot_ranges)
    for plot in plots:
        if not plot(cols, outdir, written):
            skipped.append(plot.__name__.removeprefix("plot_"))
    m = metrics(cols)
    m["source"] = os.path.abspath(log_path)
    m["plots"] = written
    m["skipped"] = skipped
    with open(os.path.join(outdir, "metrics.json"), "w") as f:
        json.dump(json_safe(m), f, indent=2, allow_nan=False)
        f.write("\n")
    print(f"plot_run: {len(written)} plots, metrics.json in {outdir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
