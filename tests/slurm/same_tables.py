#!/usr/bin/python3
"""Whether two ocpbench tables hold the same rows on every column that is not a time.

    same_tables.py A.csv B.csv

Result tables are compared row by row (both are sorted by case); history and trajectory
tables case by case, since a merged one is ordered by case and an unsharded one by plan. Exit
0 if equal, 1 with the first difference named.
"""
import csv
import sys

TIMES = {"wall_ms", "ms_per_iteration", "derivatives_ms", "backward_ms", "forward_ms", "date", "time_s"}


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{path}: empty")
    return rows[0], rows[1:]


def main(a, b):
    header_a, rows_a = read(a)
    header_b, rows_b = read(b)
    if header_a != header_b:
        sys.exit(f"{a} and {b}: different headers")
    keep = [i for i, name in enumerate(header_a) if name not in TIMES]
    if header_a[:5] == ["task", "horizon", "integrator", "solver", "variant"]:  # history / trajectories
        rows_a = sorted(rows_a, key=lambda r: (r[0], int(r[1]), r[2], r[3], r[4]))
        rows_b = sorted(rows_b, key=lambda r: (r[0], int(r[1]), r[2], r[3], r[4]))
    if len(rows_a) != len(rows_b):
        sys.exit(f"{a}: {len(rows_a)} rows, {b}: {len(rows_b)}")
    for n, (ra, rb) in enumerate(zip(rows_a, rows_b), start=2):
        for i in keep:
            if ra[i] != rb[i]:
                sys.exit(f"row {n}, column {header_a[i]}: {a} has '{ra[i]}', {b} has '{rb[i]}'")
    print(f"same: {a} and {b} ({len(rows_a)} rows, {len(keep)} of {len(header_a)} columns compared)")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
