#!/usr/bin/env python3
"""The README's main results table from one run's summaries (scripts/run.sh calls it).

    main_table.py results/default_summary.csv results/estimation_summary.csv --readme README.md

Each row of the table names, per column, the runs it quotes (task, T, solver, variant); a cell
shows each run's median wall time [ms], "—" with the reason where it did not converge, and the
fastest converged run of the row in bold. The table is replaced between the README's
<!-- main table --> markers and the heading's revision is the runs' git revision.
"""
import argparse
import csv
import re
import sys

# One item of a cell: (label, source, task, T, solver, variant, note, compared). Source "d" is the
# default plan's summary, "e" the estimation plan's; compared=False keeps an item out of the bold
# (Ceres single shooting solves another problem: no process noise).
def item(label, task, T, solver, variant="default", source="d", note="", compared=True):
    return (label, source, task, T, solver, variant, note, compared)


CONT = "init=continuation"
LU = "linear_update=true"
ROWS = [
    ("pendulum_window (H = 200)", "MHE window: θ, x_0, process noise",
     [[item("PDDP", "pendulum_window", 200, "pddp", source="e"), item("PDDP-GN", "pendulum_window", 200, "pddp-gn", source="e")],
      [item("", "pendulum_window", 200, "ipopt", source="e")], [item("", "pendulum_window", 200, "sqp", source="e")],
      [item("Ceres", "pendulum_window", 200, "ceres", source="e")]]),
    ("cartpole_window (H = 200)", "MHE window",
     [[item("PDDP", "cartpole_window", 200, "pddp", source="e"), item("PDDP-GN", "cartpole_window", 200, "pddp-gn", source="e")],
      [item("", "cartpole_window", 200, "ipopt", source="e")], [item("", "cartpole_window", 200, "sqp", source="e")],
      [item("Ceres", "cartpole_window", 200, "ceres", source="e")]]),
    ("quadrotor_window (H = 200)", "MHE window, nx = 12, 5 parameters",
     [[item("PDDP", "quadrotor_window", 200, "pddp", source="e"), item("PDDP-GN", "quadrotor_window", 200, "pddp-gn", source="e")],
      [item("", "quadrotor_window", 200, "ipopt", source="e")], [item("", "quadrotor_window", 200, "sqp", source="e")],
      [item("Ceres", "quadrotor_window", 200, "ceres", source="e")]]),
    ("cartpole_mpc_window (H = 200)", "window of a closed-loop run",
     [[item("PDDP", "cartpole_mpc_window", 200, "pddp", source="e"), item("PDDP-GN", "cartpole_mpc_window", 200, "pddp-gn", source="e")],
      [item("", "cartpole_mpc_window", 200, "ipopt", source="e")], [item("", "cartpole_mpc_window", 200, "sqp", source="e")],
      [item("Ceres", "cartpole_mpc_window", 200, "ceres", source="e")]]),
    ("alpha_pinene (367)", "5 rate constants, COPS data",
     [[item("PDDP", "alpha_pinene", 367, "pddp", source="e"), item("PDDP-GN", "alpha_pinene", 367, "pddp-gn", source="e")],
      [item("", "alpha_pinene", 367, "ipopt", source="e")], [item("", "alpha_pinene", 367, "sqp", source="e")],
      [item("Ceres", "alpha_pinene", 367, "ceres", source="e")]]),
    ("gas_oil (194)", "3 rate constants from θ = 0 (on its bounds), COPS data",
     [[item("PDDP", "gas_oil", 194, "pddp", source="e"), item("PDDP-GN", "gas_oil", 194, "pddp-gn", source="e")],
      [item("", "gas_oil", 194, "ipopt", source="e")], [item("", "gas_oil", 194, "sqp", source="e")],
      [item("Ceres", "gas_oil", 194, "ceres", source="e")]]),
    ("methanol (233)", "5 rate constants, a rational model, COPS data",
     [[item("PDDP", "methanol", 233, "pddp", source="e"), item("PDDP-GN", "methanol", 233, "pddp-gn", source="e")],
      [item("", "methanol", 233, "ipopt", source="e")], [item("", "methanol", 233, "sqp", source="e")],
      [item("Ceres", "methanol", 233, "ceres", source="e")]]),
    ("marine (200)", "15 rates and x_0 from θ = 0, COPS data",
     [[item("PDDP", "marine", 200, "pddp", source="e"), item("PDDP-GN", "marine", 200, "pddp-gn", source="e")],
      [item("", "marine", 200, "ipopt", source="e")], [item("", "marine", 200, "sqp", source="e")],
      [item("Ceres", "marine", 200, "ceres", source="e"),
       item("single shooting", "marine", 200, "ceres-single-shooting", source="e", compared=False)]]),
    ("cartpole_estimation (100)", "θ = 3 masses/lengths from data",
     [[item("PDDP-GN", "cartpole_estimation", 100, "pddp-gn"), item("PDDP", "cartpole_estimation", 100, "pddp")],
      [item("", "cartpole_estimation", 100, "ipopt")], [item("", "cartpole_estimation", 100, "sqp")],
      [item("L-BFGS", "cartpole_estimation", 100, "lbfgs"), item("SLSQP", "cartpole_estimation", 100, "slsqp"),
       item("bilevel-LBFGS", "cartpole_estimation", 100, "bilevel-lbfgs"),
       item("BOBYQA", "cartpole_estimation", 100, "bilevel-bobyqa")]]),
    ("cartpole (100), θ free", "masses and length co-optimised",
     [[item("PDDP-GN-MS (linear update)", "cartpole", 100, "pddp-gn-ms", LU),
       item("PDDP-MS (linear update)", "cartpole", 100, "pddp-ms", LU),
       item("PDDP", "cartpole", 100, "pddp"), item("PDDP-GN", "cartpole", 100, "pddp-gn"),
       item("PDDP (max_iterations = 2000)", "cartpole", 100, "pddp", "max_iterations=2000")],
      [item("", "cartpole", 100, "ipopt")], [item("", "cartpole", 100, "sqp")], []]),
    ("switched_lq (200), θ = t1", "switch time",
     [[item("PDDP", "switched_lq", 200, "pddp"), item("PDDP-GN", "switched_lq", 200, "pddp-gn")],
      [item("", "switched_lq", 200, "ipopt")], [item("", "switched_lq", 200, "sqp")],
      [item("bilevel-LBFGS", "switched_lq", 200, "bilevel-lbfgs"), item("BOBYQA", "switched_lq", 200, "bilevel-bobyqa")]]),
    ("switched_lq_sto (200)", "2 durations, Σ = 2",
     [[item("PDDP-AL", "switched_lq_sto", 200, "pddp-al"), item("GN-AL", "switched_lq_sto", 200, "pddp-gn-al")],
      [item("", "switched_lq_sto", 200, "ipopt")], [item("", "switched_lq_sto", 200, "sqp")], []]),
    ("quadrotor_sto (90)", "3 durations, Σ = 3 s",
     [[item("PDDP-AL", "quadrotor_sto", 90, "pddp-al"),
       item("GN-AL", "quadrotor_sto", 90, "pddp-gn-al", "max_outer_iterations=3")],
      [item("", "quadrotor_sto", 90, "ipopt")], [item("", "quadrotor_sto", 90, "sqp")], []]),
    ("lift_cruise (90)", "3 durations, Σ = 60 s",
     [[item("PDDP-AL", "lift_cruise", 90, "pddp-al"), item("GN-AL", "lift_cruise", 90, "pddp-gn-al")],
      [item("", "lift_cruise", 90, "ipopt")], [item("", "lift_cruise", 90, "sqp")], []]),
    ("lift_cruise_landing (120)", "4 durations, Σ = 60 s, altitude corridor",
     [[item("PDDP-AL", "lift_cruise_landing", 120, "pddp-al"),
       item("GN-AL", "lift_cruise_landing", 120, "pddp-gn-al", "max_outer_iterations=3")],
      [item("", "lift_cruise_landing", 120, "ipopt")], [item("", "lift_cruise_landing", 120, "sqp")], []]),
    ("steering (100)", "t_f, terminal constraint",
     [[item("PDDP-AL", "steering", 100, "pddp-al"), item("GN-AL", "steering", 100, "pddp-gn-al")],
      [item("", "steering", 100, "ipopt")], [item("", "steering", 100, "sqp")], []]),
    ("robot_arm (100)", "t_f, state bounds, fixed final pose (COPS)",
     [[item("PDDP-AL", "robot_arm", 100, "pddp-al"), item("GN-AL", "robot_arm", 100, "pddp-gn-al")],
      [item("", "robot_arm", 100, "ipopt")], [item("", "robot_arm", 100, "sqp")], []]),
    ("goddard_rocket (100)", "t_f, state bounds, singular arc (COPS)",
     [[item("PDDP-AL", "goddard_rocket", 100, "pddp-al", note=" (with its state-bound funnel)"),
       item("GN-AL", "goddard_rocket", 100, "pddp-gn-al")],
      [item("", "goddard_rocket", 100, "ipopt")], [item("", "goddard_rocket", 100, "sqp")], []]),
    ("hang_glider (100)", "t_f, terminal conditions (COPS)",
     [[item("PDDP-AL", "hang_glider", 100, "pddp-al"), item("GN-AL", "hang_glider", 100, "pddp-gn-al")],
      [item("", "hang_glider", 100, "ipopt")], [item("", "hang_glider", 100, "sqp")], []]),
    ("bryson_denham (100)", "state bound",
     [[item("DDP-AL", "bryson_denham", 100, "ddp-al"), item("iLQR-AL", "bryson_denham", 100, "ilqr-al")],
      [item("", "bryson_denham", 100, "ipopt")], [item("", "bryson_denham", 100, "sqp")], []]),
    ("hanging_chain (100)", "length constraint, a catenary (COPS)",
     [[item("DDP-AL", "hanging_chain", 100, "ddp-al"), item("iLQR-AL", "hanging_chain", 100, "ilqr-al")],
      [item("", "hanging_chain", 100, "ipopt")], [item("", "hanging_chain", 100, "sqp")], []]),
    ("path_constrained_lq (100)", "path inequality",
     [[item("DDP-AL", "path_constrained_lq", 100, "ddp-al"), item("iLQR-AL", "path_constrained_lq", 100, "ilqr-al")],
      [item("", "path_constrained_lq", 100, "ipopt")], [item("", "path_constrained_lq", 100, "sqp")], []]),
    ("cartpole (80), θ fixed", "swing-up",
     [[item("iLQR", "cartpole", 80, "ilqr"), item("DDP", "cartpole", 80, "ddp"),
       item("iLQR-MS (linear update)", "cartpole", 80, "ilqr-ms", LU), item("DDP-MS (linear update)", "cartpole", 80, "ddp-ms", LU)],
      [item("", "cartpole", 80, "ipopt-fixed-theta")], [item("", "cartpole", 80, "sqp-fixed-theta")], []]),
    ("quadrotor (100), θ fixed", "flight",
     [[item("DDP", "quadrotor", 100, "ddp"), item("iLQR", "quadrotor", 100, "ilqr"),
       item("iLQR-MS (linear update)", "quadrotor", 100, "ilqr-ms", LU)],
      [item("", "quadrotor", 100, "ipopt-fixed-theta")], [item("", "quadrotor", 100, "sqp-fixed-theta")], []]),
    ("acrobot (100), θ fixed", "swing-up",
     [[item("DDP", "acrobot", 100, "ddp"), item("iLQR", "acrobot", 100, "ilqr")],
      [item("", "acrobot", 100, "ipopt-fixed-theta")], [item("", "acrobot", 100, "sqp-fixed-theta")], []]),
    ("catalyst_mixing (100)", "singular arc",
     [[item("DDP", "catalyst_mixing", 100, "ddp"), item("iLQR", "catalyst_mixing", 100, "ilqr")],
      [item("", "catalyst_mixing", 100, "ipopt")], [item("", "catalyst_mixing", 100, "sqp")], []]),
    ("acrobot (800), θ fixed", "swing-up, long horizon",
     [[item("DDP", "acrobot", 800, "ddp"), item("with continuation", "acrobot", 800, "ddp", CONT)],
      [item("", "acrobot", 800, "ipopt-fixed-theta"), item("with continuation", "acrobot", 800, "ipopt-fixed-theta", CONT)],
      [item("", "acrobot", 800, "sqp-fixed-theta"), item("with continuation", "acrobot", 800, "sqp-fixed-theta", CONT)], []]),
    ("cartpole (800), θ fixed", "swing-up, long horizon",
     [[item("DDP", "cartpole", 800, "ddp"), item("with continuation", "cartpole", 800, "ddp", CONT),
       item("iLQR-MS (linear update)", "cartpole", 800, "ilqr-ms", LU),
       item("iLQR with continuation", "cartpole", 800, "ilqr", CONT)],
      [item("", "cartpole", 800, "ipopt-fixed-theta"), item("with continuation", "cartpole", 800, "ipopt-fixed-theta", CONT)],
      [item("", "cartpole", 800, "sqp-fixed-theta"), item("with continuation", "cartpole", 800, "sqp-fixed-theta", CONT)], []]),
]

REASONS = {"max_iterations": "iteration limit", "numerical_failure": "numerical failure", "diverged": "diverged"}


def milliseconds(v):
    """Three significant figures, no exponent: 0.608, 4.29, 26.0, 133, 2450."""
    return str(int(round(v))) if v >= 100 else f"{v:#.3g}"


def load(path):
    with open(path, newline="") as f:
        return {(r["task"], int(r["horizon"]), r["solver"], r["variant"]): r for r in csv.DictReader(f)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("default_summary")
    ap.add_argument("estimation_summary")
    ap.add_argument("--default-csv", default="results/default.csv", help="for the runs' git revision")
    ap.add_argument("--readme", required=True)
    args = ap.parse_args()
    sources = {"d": load(args.default_summary), "e": load(args.estimation_summary)}
    missing = []
    lines = ["| task (T) | what varies | PDDP family | Ipopt | SQP | NLopt / bilevel / Ceres |", "|---|---|---|---|---|---|"]
    for label, what, cells in ROWS:
        found = []
        for cell in cells:
            found.append([])
            for (name, source, task, T, solver, variant, note, compared) in cell:
                row = sources[source].get((task, T, solver, variant))
                if row is None:
                    missing.append(f"{task} T={T} {solver} [{variant}]")
                    continue
                ok = row["status"] == "converged"
                found[-1].append((name, float(row["wall_ms_median"]) if ok else None, row["status"], note, compared))
        times = [t for cell in found for (_, t, _, _, c) in cell if t is not None and c]
        fastest = min(times) if times else None
        texts = []
        for cell in found:
            parts = []
            for name, t, status, note, _ in cell:
                if t is None:
                    value = "— (" + REASONS.get(status, status.replace("_", " ")) + ")"
                else:
                    value = milliseconds(t)
                    if t == fastest:
                        value = f"**{value}**"
                parts.append((name + " " if name else "") + value + note)
            texts.append(", ".join(parts))
        lines.append(f"| {label} | {what} | " + " | ".join(texts) + " |")
    if missing:
        sys.exit("main_table.py: runs missing from the summaries: " + "; ".join(missing))
    with open(args.default_csv, newline="") as f:
        revisions = sorted({r["git_revision"] for r in csv.DictReader(f)})
    revision = revisions[0] if len(revisions) == 1 else "/".join(revisions)
    text = open(args.readme).read()
    begin, end = "<!-- main table: generated by bench/main_table.py (scripts/run.sh) -->", "<!-- end of main table -->"
    if begin not in text or end not in text:
        sys.exit(f"main_table.py: {args.readme} lacks the markers {begin} … {end}")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    head = re.sub(r"(### Main results \(`results/default_summary.md`, revision )[^,]+", r"\g<1>" + revision, head)
    with open(args.readme, "w") as f:
        f.write(head + begin + "\n" + "\n".join(lines) + "\n" + end + tail)


if __name__ == "__main__":
    main()
