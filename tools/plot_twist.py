#!/usr/bin/env python3
"""Draws the twist experiment's log like the paper's Figs. 4 and 5.

Usage: plot_twist.py LOG_CSV OUT_DIR   (run with Debian's /usr/bin/python3)

LOG_CSV is the twist log (columns t, x, y, z, qx, qy, qz, qw, yaw, yaw_ref, qz_ref, qw_ref,
residual_norm_before_update, residual_baumgarte_before_update,
residual_without_baumgarte_before_update, contact_error_before_update, update_ms, ...,
max_slip, status). Every residual is F at the start of the update: the solution the update
started from at the measured state (docs/experiments.md). Writes
  OUT_DIR/fig4.png  base position, base quaternion (with the yaw reference's qz, qw dotted)
                    and the residual norm ||F|| (log scale) against time;
  OUT_DIR/fig5.png  ||F|| split into the Baumgarte rows and the rest, beside that plan's
                    original contact error psi, on one log-scale axis.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Values at or below zero (or not finite) are left out of the log-scale curves (gaps).


def column(rows, name):
    out = []
    for r in rows:
        try:
            out.append(float(r[name]))
        except (KeyError, TypeError, ValueError):
            out.append(float("nan"))
    return out


def read_rows(path, script):
    """The log's rows (dicts by column name); exits naming `script` when there are none."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{script}: no rows in {path}")
    return rows


def save(fig, out):
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def positive(values):
    return [v if (math.isfinite(v) and v > 0.0) else float("nan") for v in values]


def fig4(rows, t, out):
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    ax = axes[0]
    for name, color in (("x", "tab:blue"), ("y", "tab:orange"), ("z", "tab:green")):
        ax.plot(t, column(rows, name), color=color, lw=1.2, label=name)
    ax.set_ylabel("base position [m]")
    ax.legend(loc="best", fontsize=8, ncol=3)
    ax.grid(True, lw=0.3)

    ax = axes[1]
    for name, color in (("qx", "tab:blue"), ("qy", "tab:orange"), ("qz", "tab:green"),
                        ("qw", "tab:red")):
        ax.plot(t, column(rows, name), color=color, lw=1.2, label=name)
    for name, color, label in (("qz_ref", "tab:green", "qz ref"), ("qw_ref", "tab:red", "qw ref")):
        ax.plot(t, column(rows, name), color=color, lw=1.2, ls=":", label=label)
    ax.set_ylabel("base quaternion")
    ax.set_ylim(-1.1, 1.1)
    ax.legend(loc="best", fontsize=8, ncol=3)
    ax.grid(True, lw=0.3)

    ax = axes[2]
    ax.semilogy(t, positive(column(rows, "residual_norm_before_update")), color="k", lw=1)
    ax.set_ylabel("||F|| before update")
    ax.set_xlabel("t [s]")
    ax.grid(True, which="both", lw=0.3)

    fig.suptitle("Twisting motion of the quadruped (cf. paper Fig. 4)")
    save(fig, out)


def fig5(rows, t, out):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for name, color, ls, label in (
            ("residual_norm_before_update", "k", "-", "||F|| (total)"),
            ("residual_baumgarte_before_update", "tab:blue", "--", "||F|| of the Baumgarte rows"),
            ("residual_without_baumgarte_before_update", "tab:green", ":",
             "||F|| without the Baumgarte rows"),
            ("contact_error_before_update", "tab:red", "-.", "contact error psi")):
        ax.semilogy(t, positive(column(rows, name)), color=color, lw=1.2, ls=ls, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("norm")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title("Residual and contact error at the start of each update (cf. paper Fig. 5)")
    save(fig, out)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_twist.py LOG_CSV OUT_DIR")
    path, out_dir = sys.argv[1], sys.argv[2]
    rows = read_rows(path, "plot_twist.py")
    os.makedirs(out_dir, exist_ok=True)
    t = column(rows, "t")
    fig4(rows, t, os.path.join(out_dir, "fig4.png"))
    fig5(rows, t, os.path.join(out_dir, "fig5.png"))


if __name__ == "__main__":
    main()
