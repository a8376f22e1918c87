#!/usr/bin/env bash
# Sets up, builds (Release) and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p results
./build/bench/ocpbench list
# The default task (θ fixed), solved by full-second-order DDP, iLQR, Ipopt and the sparse SQP.
./build/bench/ocpbench solve --task cartpole --solver ddp --full
./build/bench/ocpbench solve --task cartpole --solver ilqr
./build/bench/ocpbench solve --task cartpole --solver ipopt-fixed-theta
./build/bench/ocpbench solve --task cartpole --solver sqp-fixed-theta
# Time to solution against the horizon, DDP / iLQR / Ipopt / SQP in one run (results/solver_scaling.csv).
./build/bench/solver_scaling results/solver_scaling.csv 3 1600
# PDDP time per iteration against the horizon (results/pddp_scaling.csv) and one iteration's
# parts against a fixed-size Riccati floor (results/pddp_backward_benchmark.csv).
./build/bench/pddp_scaling results/pddp_scaling.csv
./build/bench/pddp_backward_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=csv > results/pddp_backward_benchmark.csv
mkdir -p results/plots
/usr/bin/python3 bench/plot_scaling.py results/pddp_scaling.csv results/plots/pddp_scaling.png
