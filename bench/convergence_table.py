#!/usr/bin/python3
"""The convergence table: for every task and horizon of a summary CSV (ocpbench plan's
*_summary.csv), the iterations and status of every solver family, and whether each reached the
best cost of the group (to 1e-6 relative). Writes Markdown.

usage: convergence_table.py SUMMARY.csv [SUMMARY.csv ...] --out results/convergence.md
"""
import argparse
import csv
from collections import OrderedDict

FAMILIES = [
    ("DDP family (shooting)", lambda s: "ddp" in s or "ilqr" in s),
    ("Ipopt", lambda s: s.startswith("ipopt")),
    ("SQP", lambda s: s.startswith("sqp")),
    ("other baselines", lambda s: True),
]
MARK = {"converged": "ok", "max_iterations": "max-it", "numerical_failure": "FAIL", "diverged": "DIVERGED"}


def family_of(solver):
    for name, test in FAMILIES:
        if test(solver):
            return name
    return FAMILIES[-1][0]


def cell(row):
    variant = "" if row["variant"] == "default" else " [" + row["variant"] + "]"
    status = MARK.get(row["status"], row["status"])
    text = f'{row["solver"]}{variant}: {row["iterations_median"]} {status}'
    try:  # cost_gap = (J - J_best) / max(1, |J_best|) over the group's converged runs
        gap = float(row["cost_gap"])
        if row["status"] == "converged" and gap > 1e-6:
            text += f" (cost gap {gap:.3g}: another minimum)"
    except ValueError:
        pass
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("summaries", nargs="+")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    groups = OrderedDict()
    for path in args.summaries:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                key = (row["task"], int(row["horizon"]))
                groups.setdefault(key, {name: [] for name, _ in FAMILIES})[family_of(row["solver"])].append(row)
    lines = [
        "| task | T | " + " | ".join(name for name, _ in FAMILIES) + " |",
        "|---|---|" + "---|" * len(FAMILIES),
    ]
    for (task, horizon), families in sorted(groups.items()):
        cells = ["<br>".join(cell(r) for r in families[name]) or "—" for name, _ in FAMILIES]
        lines.append(f"| {task} | {horizon} | " + " | ".join(cells) + " |")
    legend = ("Iterations are medians over the repeats; ok = converged, max-it = iteration limit, "
              "FAIL = numerical failure. 'another minimum' marks a converged run whose cost is above "
              "the best of its task, horizon and θ mode by more than 1e-6 · max(1, |J_best|). With init=continuation "
              "the iterations are summed over the grids.\n")
    with open(args.out, "w") as f:
        f.write(legend + "\n" + "\n".join(lines) + "\n")
    print(f"wrote {args.out} ({len(groups)} task/horizon groups)")


if __name__ == "__main__":
    main()
