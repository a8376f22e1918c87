#!/usr/bin/python3
"""Plots of the closed-loop adaptive-MPC runs (tables from build/bench/adaptive_mpc_benchmark).

Usage: /usr/bin/python3 bench/plot_adaptive.py [results/adaptive_mpc_trace.csv] [results/plots]
Writes adaptive_<run>.png: for cartpole runs the cart position, pole angle (wrapped), force and
the pole mass and half-length estimates; for the quadrotor the altitude, the distance to the
goal, the total thrust and the mass estimate; for the ant the torso's x, y and height, the
distance to the goal and the torso-mass estimate — the four controllers against time (dotted:
the plant's parameter; dashed: the fixed-model controllers' open-loop plans, run without
feedback); and adaptive_<run>_times.png, the distribution of the solve time per control step for
each controller in closed loop (log-spaced bins; the estimation part of the adaptive ones
hatched).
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

def vec(text):
    return [float(v) for v in text.split()]


def panels(run):
    """(label, function of a row) per panel, and the plant's parameter line per panel (or None)."""
    if run.startswith("ant"):
        return [("torso x [m]", lambda r: vec(r["x"])[0], 0.5),
                ("torso y [m]", lambda r: vec(r["x"])[1], None),
                ("torso height [m]", lambda r: vec(r["x"])[2], None),
                ("distance to goal [m]", lambda r: math.hypot(vec(r["x"])[0] - 0.5, vec(r["x"])[1]), None),
                ("torso mass estimate [kg]", lambda r: vec(r["theta"])[0], 5.0)]
    if run.startswith("quadrotor"):
        goal = (1.0, 1.0, 1.0)
        return [("altitude z [m]", lambda r: vec(r["x"])[2], None),
                ("distance to goal [m]", lambda r: math.dist(vec(r["x"])[:3], goal), None),
                ("total thrust [N]", lambda r: sum(vec(r["u"])), None),
                ("mass estimate [kg]", lambda r: vec(r["theta"])[0], 0.7)]
    cartpole = [("cart position [m]", lambda r: vec(r["x"])[0], None),
                ("pole angle [rad]", lambda r: math.remainder(vec(r["x"])[1], 2 * math.pi), None),
                ("force [N]", lambda r: vec(r["u"])[0], None),
                ("pole mass estimate [kg]", lambda r: vec(r["theta"])[1], None if "drop" in run else 0.4),
                ("half-length estimate [m]", lambda r: vec(r["theta"])[2], 0.8)]
    if "wind" in run:  # the fourth parameter: the wind force on the cart (2 N in the benchmark run)
        cartpole.append(("wind force estimate [N]", lambda r: vec(r["theta"])[3], 2.0))
    return cartpole


def main():
    source = sys.argv[1] if len(sys.argv) > 1 else "results/adaptive_mpc_trace.csv"
    target = sys.argv[2] if len(sys.argv) > 2 else "results/plots"
    os.makedirs(target, exist_ok=True)
    runs = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in csv.DictReader(open(source)):
        runs[r["run"]][r["controller"]].append(r)
    for run, controllers in runs.items():
        spec = panels(run)
        fig, axes = plt.subplots(len(spec), 1, figsize=(8, 2 * len(spec)), sharex=True)
        for name, rows in controllers.items():
            t = [float(r["time"]) for r in rows]
            for ax, (label, value, _) in zip(axes, spec):
                ax.plot(t, [value(r) for r in rows], label=name, linestyle="--" if name.endswith("open loop") else "-")
        for ax, (label, _, plant) in zip(axes, spec):
            if plant is not None:
                ax.axhline(plant, color="k", linestyle=":")
            ax.set_ylabel(label, fontsize=8)
            ax.grid(True, alpha=0.3)
        axes[0].legend(fontsize=7)
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(f"adaptive MPC, run '{run}' (dotted: plant)")
        save(fig, os.path.join(target, f"adaptive_{run}.png"))
        plot_times(run, controllers, target)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"wrote {path}")


def plot_times(run, controllers, target):
    """Histogram of the per-step solve times of each controller of one run."""
    steps = {name: [r for r in rows if float(r["solve_ms"]) > 0.0] for name, rows in controllers.items()
             if not name.endswith("open loop")}  # an open-loop run has one solve, not one per step
    everything = [float(r["solve_ms"]) for rows in steps.values() for r in rows]
    everything += [float(r.get("estimation_ms") or 0.0) for rows in steps.values() for r in rows]
    everything = [v for v in everything if v > 0.0]
    if not everything:
        return
    low, high = max(min(everything), 1e-2), max(everything)  # times under 10 µs fall into the first bin
    bins = [low * (high / low) ** (k / 30) for k in range(31)] if high > low else 10
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for name, rows in steps.items():
        total = [float(r["solve_ms"]) for r in rows]
        ax.hist(total, bins=bins, histtype="step", label=name)
        estimation = [float(r.get("estimation_ms") or 0.0) for r in rows]
        if any(e > 0.0 for e in estimation):
            ax.hist([max(e, low) for e in estimation if e > 0.0], bins=bins, histtype="step", hatch="//", alpha=0.4,
                    label=f"{name}: estimation part")
    ax.set_xscale("log")
    ax.set_xlabel("solve time per control step [ms]")
    ax.set_ylabel("steps")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    ax.set_title(f"adaptive MPC, run '{run}': time per step")
    save(fig, os.path.join(target, f"adaptive_{run}_times.png"))


if __name__ == "__main__":
    main()
