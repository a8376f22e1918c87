#!/usr/bin/python3
"""Plots of the closed-loop adaptive-MPC runs (tables from build/bench/adaptive_mpc_benchmark).

Usage: /usr/bin/python3 bench/plot_adaptive.py [results/adaptive_mpc_trace.csv] [results/plots]
Writes adaptive_<run>.png: cart position, pole angle (wrapped) and force of the four controllers,
and the pole mass and half-length estimates against time (dotted: the plant's values).
Uses Debian's python3-matplotlib.
"""
import collections
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TRUE = {"noiseless": (0.4, 0.8), "noise_0.01": (0.4, 0.8), "payload_drop": (None, 0.8)}


def main():
    source = sys.argv[1] if len(sys.argv) > 1 else "results/adaptive_mpc_trace.csv"
    target = sys.argv[2] if len(sys.argv) > 2 else "results/plots"
    os.makedirs(target, exist_ok=True)
    runs = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in csv.DictReader(open(source)):
        runs[r["run"]][r["controller"]].append(r)
    for run, controllers in runs.items():
        fig, axes = plt.subplots(5, 1, figsize=(8, 10), sharex=True)
        for name, rows in controllers.items():
            t = [float(r["time"]) for r in rows]
            axes[0].plot(t, [float(r["x0"]) for r in rows], label=name)
            axes[1].plot(t, [math.remainder(float(r["x1"]), 2 * math.pi) for r in rows], label=name)
            axes[2].step(t, [float(r["u"]) for r in rows], where="post", label=name)
            axes[3].plot(t, [float(r["theta1"]) for r in rows], label=name)
            axes[4].plot(t, [float(r["theta2"]) for r in rows], label=name)
        mp, l = TRUE.get(run, (None, None))
        if mp is not None:
            axes[3].axhline(mp, color="k", linestyle=":")
        if l is not None:
            axes[4].axhline(l, color="k", linestyle=":")
        for ax, name in zip(axes, ["cart position [m]", "pole angle [rad]", "force [N]", "pole mass estimate [kg]",
                                   "half-length estimate [m]"]):
            ax.set_ylabel(name, fontsize=8)
            ax.grid(True, alpha=0.3)
        axes[0].legend(fontsize=7)
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(f"cartpole adaptive MPC, run '{run}' (dotted: plant)")
        fig.tight_layout()
        path = os.path.join(target, f"adaptive_{run}.png")
        fig.savefig(path, dpi=100)
        plt.close(fig)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
