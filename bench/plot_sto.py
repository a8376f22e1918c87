#!/usr/bin/python3
"""Plots of the switching-time tasks (tables from build/bench/sto_report).

Usage: /usr/bin/python3 bench/plot_sto.py [results] [results/plots]
Writes sto_<task>.png: states and controls against physical time, one line per solver, mode
boundaries (of the PDDP-AL solution) as vertical lines; and sto_durations.png: the mode durations
over PDDP-AL's inner iterations, one panel per task. Uses Debian's python3-matplotlib.
"""
import collections
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    source = sys.argv[1] if len(sys.argv) > 1 else "results"
    target = sys.argv[2] if len(sys.argv) > 2 else "results/plots"
    os.makedirs(target, exist_ok=True)
    rows = list(csv.DictReader(open(os.path.join(source, "sto_trajectories.csv"))))
    series = collections.defaultdict(lambda: collections.defaultdict(lambda: collections.defaultdict(list)))
    boundaries = collections.defaultdict(set)
    for r in rows:
        series[r["task"]][(r["kind"], int(r["index"]))][r["solver"]].append((float(r["time"]), float(r["value"])))
    for r in rows:
        if r["solver"] == "pddp-al" and r["kind"] == "x" and r["index"] == "0":
            boundaries[r["task"]].add((int(r["mode"]), float(r["time"])))
    for task, per_series in series.items():
        keys = sorted(per_series)
        cols = min(3, len(keys))
        nrows = (len(keys) + cols - 1) // cols
        fig, axes = plt.subplots(nrows, cols, figsize=(3.6 * cols, 2.4 * nrows), squeeze=False)
        starts = {}
        for mode, t in boundaries[task]:
            starts[mode] = min(starts.get(mode, t), t)
        for k, key in enumerate(keys):
            ax = axes[k // cols][k % cols]
            for solver, points in per_series[key].items():
                t, v = zip(*points)
                ax.plot(t, v, label=solver, drawstyle="steps-post" if key[0] == "u" else "default",
                        linestyle="--" if solver != "pddp-al" else "-")
            for mode, t in starts.items():
                if mode > 0:
                    ax.axvline(t, color="k", linestyle=":", linewidth=0.8)
            ax.set_title(f"{key[0]}[{key[1]}]", fontsize=9)
            ax.grid(True, alpha=0.3)
        for k in range(len(keys), nrows * cols):
            axes[k // cols][k % cols].axis("off")
        axes[0][0].legend(fontsize=7)
        fig.suptitle(f"{task}: states x and controls u against time [s]; dotted: mode switches (PDDP-AL)")
        fig.tight_layout()
        path = os.path.join(target, f"sto_{task}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        print(f"wrote {path}")
    durations = list(csv.DictReader(open(os.path.join(source, "sto_durations.csv"))))
    tasks = list(dict.fromkeys(r["task"] for r in durations))
    if tasks:
        fig, axes = plt.subplots(1, len(tasks), figsize=(3.6 * len(tasks), 3.0), squeeze=False)
        for ax, task in zip(axes[0], tasks):
            by_mode = collections.defaultdict(list)
            for r in durations:
                if r["task"] == task:
                    by_mode[int(r["mode"])].append((int(r["iteration"]), float(r["duration"])))
            for mode, points in sorted(by_mode.items()):
                it, d = zip(*points)
                ax.plot(it, d, label=f"d{mode + 1}")
            ax.set_xscale("log")
            ax.set_xlabel("PDDP-AL inner iteration")
            ax.set_ylabel("duration [s]")
            ax.set_title(task, fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        path = os.path.join(target, "sto_durations.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
