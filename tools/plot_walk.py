#!/usr/bin/env python3
"""Draws the walking experiment's log (docs/walking.md).

Usage: plot_walk.py LOG_CSV OUT_DIR [MU]   (run with Debian's /usr/bin/python3)

LOG_CSV is the walk log: t, the base (x, y, z, qx, qy, qz, qw, yaw), its velocity in the
heading frame (v_forward, v_lateral, v_vertical, yaw_rate), the command (cmd_vx, cmd_vy,
cmd_yaw_rate), per foot F in LF, LH, RF, RH the columns F_foot_z, F_stance and the plan's
force F_fx, F_fy, F_fz (world, N), then min_cone_margin, update_ms, iterations, status.
MU is the friction coefficient of the cones (default 0.6). Writes into OUT_DIR
  fig_velocity.png  forward and lateral velocity and yaw rate against the command;
  fig_feet.png      each foot's height, its stance phases shaded;
  fig_forces.png    each foot's planned normal force, and its tangential magnitude against
                    MU times the normal force (the problem's default cone, the 4-face
                    pyramid, is inscribed in that circle: a plan reaches the circle only at
                    the pyramid's edges, docs/inequalities.md);
  fig_timing.png    the update time of every control period against the sampling period.
"""
import math
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.dont_write_bytecode = True  # nothing written beside the tools (an installed copy)
from plot_twist import column, read_rows, save  # noqa: E402  (the tools' logs and figures)

FEET = ("LF", "LH", "RF", "RH")
DEFAULT_MU = 0.6


def stance_spans(t, stance):
    """The [start, end) times of each run of stance flags 1 (a sample holds until the next)."""
    spans, start = [], None
    for k, (tk, flag) in enumerate(zip(t, stance)):
        if flag == 1.0 and start is None:
            start = tk
        elif flag != 1.0 and start is not None:
            spans.append((start, tk))
            start = None
        if k == len(t) - 1 and start is not None:
            spans.append((start, tk))
    return spans


def shade_stance(ax, t, stance):
    for k, (a, b) in enumerate(stance_spans(t, stance)):
        ax.axvspan(a, b, color="tab:gray", alpha=0.2, lw=0, label="stance" if k == 0 else None)


def fig_velocity(rows, t, out):
    panels = (("v_forward", "cmd_vx", "forward velocity [m/s]"),
              ("v_lateral", "cmd_vy", "lateral velocity [m/s]"),
              ("yaw_rate", "cmd_yaw_rate", "yaw rate [rad/s]"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 7.5), sharex=True)
    for ax, (measured, command, label) in zip(axes, panels):
        ax.plot(t, column(rows, measured), color="tab:blue", lw=0.9, label="measured")
        ax.plot(t, column(rows, command), color="k", lw=1.2, ls="--", label="command")
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Base velocity in the heading frame against the command")
    save(fig, out)


def fig_feet(rows, t, out):
    fig, axes = plt.subplots(len(FEET), 1, figsize=(7, 8), sharex=True, sharey=True)
    for ax, foot in zip(axes, FEET):
        shade_stance(ax, t, column(rows, foot + "_stance"))
        ax.plot(t, column(rows, foot + "_foot_z"), color="tab:green", lw=1.0, label="height")
        ax.set_ylabel(foot + " z [m]")
        ax.grid(True, lw=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Foot heights (shaded: the gait's stance phases)")
    save(fig, out)


def fig_forces(rows, t, out, mu):
    fig, axes = plt.subplots(len(FEET), 1, figsize=(7, 8), sharex=True, sharey=True)
    for ax, foot in zip(axes, FEET):
        fz = column(rows, foot + "_fz")
        tangential = [math.hypot(x, y)
                      for x, y in zip(column(rows, foot + "_fx"), column(rows, foot + "_fy"))]
        ax.plot(t, fz, color="tab:blue", lw=1.0, label="normal f_z")
        ax.plot(t, tangential, color="tab:red", lw=1.0, label="tangential |f_xy|")
        ax.plot(t, [mu * f for f in fz], color="tab:red", lw=0.9, ls=":",
                label=f"mu f_z (mu = {mu:g})")
        ax.set_ylabel(foot + " force [N]")
        ax.grid(True, lw=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("The plans' contact forces f_0 against the friction cone")
    save(fig, out)


def sampling_period_ms(t):
    """The median spacing of the log's times, in ms (2.5 ms, 400 Hz, for a single row)."""
    steps = [b - a for a, b in zip(t, t[1:]) if math.isfinite(a) and math.isfinite(b) and b > a]
    return 1e3 * statistics.median(steps) if steps else 2.5


def fig_timing(rows, t, out):
    period = sampling_period_ms(t)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, column(rows, "update_ms"), color="k", lw=0.6, label="update")
    ax.axhline(period, color="tab:red", lw=1.2, ls="--",
               label=f"sampling period {period:.3g} ms")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("update time [ms]")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title("Update time of every control period")
    save(fig, out)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit("usage: plot_walk.py LOG_CSV OUT_DIR [MU]")
    path, out_dir = sys.argv[1], sys.argv[2]
    mu = DEFAULT_MU
    if len(sys.argv) == 4:
        try:
            mu = float(sys.argv[3])
        except ValueError:
            mu = float("nan")
        if not (math.isfinite(mu) and mu > 0.0):
            sys.exit(f"plot_walk.py: MU must be a positive number, got '{sys.argv[3]}'")
    rows = read_rows(path, "plot_walk.py")
    os.makedirs(out_dir, exist_ok=True)
    t = column(rows, "t")
    fig_velocity(rows, t, os.path.join(out_dir, "fig_velocity.png"))
    fig_feet(rows, t, os.path.join(out_dir, "fig_feet.png"))
    fig_forces(rows, t, os.path.join(out_dir, "fig_forces.png"), mu)
    fig_timing(rows, t, os.path.join(out_dir, "fig_timing.png"))


if __name__ == "__main__":
    main()
