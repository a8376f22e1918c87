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
