#!/usr/bin/python3
"""Plots PDDP time per iteration against the horizon from results/pddp_scaling.csv.

Usage: /usr/bin/python3 bench/plot_scaling.py [results/pddp_scaling.csv] [results/plots/pddp_scaling.png]
Uses Debian's python3-matplotlib (the python3 first on PATH may lack it).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    source = sys.argv[1] if len(sys.argv) > 1 else "results/pddp_scaling.csv"
    target = sys.argv[2] if len(sys.argv) > 2 else "results/plots/pddp_scaling.png"
    rows = list(csv.DictReader(open(source)))
    if not rows:
        sys.exit(f"plot_scaling: {source} has no rows")
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for solver in sorted({r["solver"] for r in rows}):
        mine = [r for r in rows if r["solver"] == solver]
        T = [int(r["horizon"]) for r in mine]
        median = [float(r["ms_per_iteration_median"]) for r in mine]
        low = [m - float(r["ms_per_iteration_min"]) for m, r in zip(median, mine)]
        high = [float(r["ms_per_iteration_max"]) - m for m, r in zip(median, mine)]
        ax.errorbar(T, median, yerr=[low, high], marker="o", capsize=3, label=solver)
    reference_T = [int(r["horizon"]) for r in rows if r["solver"] == rows[0]["solver"]]
    first = float(rows[0]["ms_per_iteration_median"])
    ax.plot(reference_T, [first * t / reference_T[0] for t in reference_T], "k:", label="linear in T")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("horizon T (stages)")
    ax.set_ylabel("time per iteration [ms] (median, min-max)")
    ax.set_title(f"{rows[0]['task']}: PDDP time per iteration")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(target, dpi=120)
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
