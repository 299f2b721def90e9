#!/usr/bin/env python3
"""Turns bench_rbd's Google Benchmark JSON into the dynamics table of the README.

Usage: bench_table.py BENCH_JSON [OUT_MD]

Medians over the repetitions in the file (run bench_rbd with --benchmark_repetitions), in ns
per call, beside MuJoCo's figures from the same run and the Pinocchio 3.7 figures of the
reference machine (BENCHMARKS.md: median of 5 processes, x86_64 AVX-512 at about 3.36 GHz).
"""
import json
import sys

# Pinocchio v3.7.0, ns per call, from the project's reference measurements.
PINOCCHIO = {
    "chain:4": {"rnea": 545, "aba": 1153, "crba": 310},
    "chain:8": {"rnea": 1127, "aba": 2382, "crba": 716},
    "chain:16": {"rnea": 2281, "aba": 5065, "crba": 1705},
    "chain:24": {"rnea": 3325, "aba": 7263, "crba": 3066},
    "chain:32": {"rnea": 4501, "aba": 9880, "crba": 4780},
    "anymal": {"rnea": 1728, "aba": 4077, "crba": 892},
}
MODELS = ["chain:4", "chain:8", "chain:16", "chain:24", "chain:32", "anymal"]
OURS = ["rnea", "aba", "crba", "minv", "fk_jacobians", "fk_acc"]
MUJOCO = ["mujoco_rne", "mujoco_fullM"]


def main():
    with open(sys.argv[1]) as f:
        doc = json.load(f)
    med = {}
    nv = {}
    for b in doc["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        algo, model = name.split("/", 1)
        t = b["real_time"]  # ns (the default unit)
        med.setdefault((algo, model), []).append(t)
        nv[model] = int(b.get("nv", 0))
    def get(algo, model):
        v = med.get((algo, model))
        if not v:
            return None
        v = sorted(v)
        return v[len(v) // 2]

    lines = []
    lines.append("| model | nv | rnea | aba | crba | minv | fk+jacobians | fk (q,v,a) | "
                 "MuJoCo rne | MuJoCo fullM | Pinocchio rnea / aba / crba | ours / Pinocchio |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for m in MODELS:
        if get("rnea", m) is None:
            continue
        cells = [m, str(nv.get(m, ""))]
        for a in OURS + MUJOCO:
            t = get(a, m)
            cells.append("-" if t is None else f"{t:.0f}")
        p = PINOCCHIO[m]
        cells.append(f"{p['rnea']} / {p['aba']} / {p['crba']}")
        ratios = [get(a, m) / p[a] for a in ("rnea", "aba", "crba")]
        cells.append(" / ".join(f"{r:.2f}" for r in ratios))
        lines.append("| " + " | ".join(cells) + " |")
    text = "\n".join(lines)
    print("ns per call (median of repetitions); MuJoCo measured in the same run:")
    print(text)
    if len(sys.argv) > 2:
        with open(sys.argv[2], "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
