#!/usr/bin/env python3
"""Draws the swing-up's time histories like the paper's Fig. 2: q, v, u and ||F||, the
residual at the start of each update (the log's residual_norm_before_update).

Usage: plot_swingup.py LOG_CSV OUT_PNG   (run with Debian's /usr/bin/python3)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    path, out = sys.argv[1], sys.argv[2]
    with open(path) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t"]) for r in rows]
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    for name, ax, label in (("q", axes[0], "q [rad]"), ("v", axes[1], "v [rad/s]"),
                            ("u", axes[2], "u [N m]")):
        for k in range(1, 5):
            ax.plot(t, [float(r[f"{name}{k}"]) for r in rows], label=f"{name}{k}", lw=1)
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=4)
    res = [max(float(r["residual_norm_before_update"]), 1e-16) for r in rows]
    axes[3].semilogy(t, res, color="k", lw=1)
    axes[3].set_ylabel("||F|| before update")
    axes[3].set_xlabel("t [s]")
    axes[3].grid(True, lw=0.3)
    fig.suptitle("Swing-up of the four-link arm (joint 4 passive)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
