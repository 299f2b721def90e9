#!/usr/bin/env python3
"""Time per update against the number of joints, ID and FD, with the paper's figures.

Usage: plot_sweep.py SUMMARY_JSON OUT_PNG   (run with Debian's /usr/bin/python3)
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def series(table, np_key="0"):
    xs, ys = [], []
    for nj in sorted(table, key=int):
        v = table[nj].get(np_key)
        if isinstance(v, (int, float)):
            xs.append(int(nj))
            ys.append(v)
    return xs, ys


def main():
    with open(sys.argv[1]) as f:
        s = json.load(f)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for key, color, label in (("id", "tab:blue", "C/GMRES (ID)"), ("fd", "tab:red", "C/GMRES (FD)")):
        if key in s:
            x, y = series(s[key])
            ax.semilogy(x, y, "o-", color=color, label=f"{label}, idmpc")
        x, y = series(s["paper"][key])
        ax.semilogy(x, y, "s--", color=color, mfc="none", alpha=0.7, label=f"{label}, paper")
    # The Newton real-time iteration's cells (idmpc sweep --solver newton|both).
    for key, color, label in (("newton-id", "tab:green", "Newton (ID)"), ("newton-fd", "tab:orange", "Newton (FD)")):
        if key in s:
            x, y = series(s[key])
            ax.semilogy(x, y, "^-", color=color, label=f"{label}, idmpc")
    ax.set_xlabel("number of joints nJ (nP = 0)")
    ax.set_ylabel("time per update [ms]")
    st = s.get("settings", {})
    ax.set_title(f"N = {st.get('N')}, kmax = {st.get('kmax')}, derivatives: {st.get('derivatives')}")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
