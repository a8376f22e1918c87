#!/usr/bin/env bash
# Sets up, builds (Release) and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p results
./build/bench/ocpbench list
for task in lqr pendulum cartpole acrobot quadrotor; do ./build/bench/ocpbench check --task "$task"; done
