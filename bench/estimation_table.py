#!/usr/bin/python3
"""The estimation benchmark's table and plot, from the rows of bench/plans/estimation.yaml.

    estimation_table.py results/estimation.csv --out results/estimation.md --plot results/plots/estimation_scaling.png

Per task and window length H, each solver's status, iterations, median time and cost, and the
estimate's error against the data's θ (the synthetic windows' θ_true, problems/estimation_windows.h;
for alpha_pinene the COPS reference fit, problems/alpha_pinene.h; none for gas_oil, methanol and marine); then, per window task and
solver, the exponent of time per window against H (least-squares slope of log time on log H,
over the H where the solver converged).
"""
import argparse
import csv
import math
import statistics
from collections import defaultdict

# The data's θ: what the windows were generated with (estimation_windows.h), the published fit
# for alpha-pinene (alpha_pinene.h, in units of 1e-5 per minute).
DATA_THETA = {
    "pendulum_window": [1.0, 1.0, 0.1],
    "cartpole_window": [1.0, 0.1, 0.5],
    "quadrotor_window": [0.6, 0.225, 5.5e-3, 5.2e-3, 9.5e-3],
    "cartpole_mpc_window": [1.0, 0.4, 0.8],  # the closed loop's plant
    "alpha_pinene": [5.92585, 2.96340, 2.04728, 27.4468, 3.99795],
}


def theta_error(task, theta_text):
    truth = DATA_THETA.get(task)
    if not truth or not theta_text:
        return float("nan")
    theta = [float(v) for v in theta_text.split()][: len(truth)]
    return max(abs(a - b) / abs(b) for a, b in zip(theta, truth))


def slope(points):
    if len(points) < 2:
        return float("nan")
    xs = [math.log(h) for h, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--plot")
    args = ap.parse_args()
    cells = defaultdict(list)
    order = []
    with open(args.csv, newline="") as f:
        for r in csv.DictReader(f):
            key = (r["task"], int(r["horizon"]), r["solver"])
            if key not in cells:
                order.append(key)
            cells[key].append(r)
    lines = [
        "# Estimation windows: PDDP, Ipopt, the SQP and Ceres on the same window",
        "",
        f"From `{args.csv}` (bench/plans/estimation.yaml). θ error: max over θ's entries of |θ − θ_data| / |θ_data|;",
        "with measurement noise σ = 0.01 the best fit is not θ_data, so the error of the converged full-state",
        "rows is the noise's effect, the same for every solver. ceres-single-shooting solves the window without",
        "process noise (another problem: its cost is not comparable with the others').",
        "",
        "| task | H | solver | status | iterations | median ms | cost | θ error |",
        "|---|---|---|---|---|---|---|---|",
    ]
    scaling = defaultdict(list)
    for key in sorted(order):
        task, horizon, solver = key
        rows = cells[key]
        first = rows[0]
        ms = statistics.median(float(r["wall_ms"]) for r in rows)
        err = theta_error(task, first["theta"])
        lines.append(
            f"| {task} | {horizon} | {solver} | {first['status']} | {first['iterations']} | {ms:.3g} | "
            f"{float(first['cost']):.10g} | {err:.2e} |"
        )
        if first["status"] == "converged" and task not in ("alpha_pinene", "gas_oil", "methanol", "marine"):  # one data set, no H
            scaling[(task, solver)].append((horizon, ms))
    lines += ["", "Time per window against H: fitted exponent p in time ∝ H^p (converged rows).", "",
              "| task | solver | exponent | H |", "|---|---|---|---|"]
    for (task, solver), points in sorted(scaling.items()):
        lines.append(f"| {task} | {solver} | {slope(points):.2f} | {', '.join(str(h) for h, _ in sorted(points))} |")
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {args.out}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        tasks = sorted({t for t, _ in scaling})
        fig, axes = plt.subplots(1, len(tasks), figsize=(6 * len(tasks), 4.5), squeeze=False)
        for ax, task in zip(axes[0], tasks):
            for (t, solver), points in sorted(scaling.items()):
                if t != task:
                    continue
                points.sort()
                ax.loglog([h for h, _ in points], [ms for _, ms in points], "o-",
                          label=f"{solver} (p = {slope(points):.2f})")
            ax.set_title(task)
            ax.set_xlabel("window length H [stages]")
            ax.set_ylabel("median time per window [ms]")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
