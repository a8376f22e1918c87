#!/usr/bin/env bash
# Sets up, builds (Release) and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p results
./build/bench/ocpbench list
# The default task, solved by full-second-order DDP and by iLQR (Gauss-Newton).
./build/bench/ocpbench solve --task cartpole --solver ddp --full
./build/bench/ocpbench solve --task cartpole --solver ilqr
# PDDP time per iteration against the horizon (results/pddp_scaling.csv) and one iteration's
# parts against a fixed-size Riccati floor (results/pddp_backward_benchmark.csv).
./build/bench/pddp_scaling results/pddp_scaling.csv
./build/bench/pddp_backward_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=csv > results/pddp_backward_benchmark.csv
mkdir -p results/plots
/usr/bin/python3 bench/plot_scaling.py results/pddp_scaling.csv results/plots/pddp_scaling.png
