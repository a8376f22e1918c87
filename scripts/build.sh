#!/usr/bin/env bash
# Configures and builds ocpbench. Release in build/ by default; OCP_SANITIZE=1 builds with
# AddressSanitizer + UndefinedBehaviorSanitizer in build-sanitize/, at -O1 with Eigen's and the
# project's assertions on (Debug), which also catches size mismatches. Extra arguments go to cmake.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${OCP_SANITIZE:-0}" = "1" ]; then
  # Benchmarks are not built here: they only time things, and compile time is CI's budget.
  dir=build-sanitize; flags=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DOCP_SANITIZE=ON -DOCP_BUILD_BENCHMARKS=OFF)
else
  dir=build; flags=(-DCMAKE_BUILD_TYPE=Release)
fi
cmake -S . -B "$dir" "${flags[@]}" -DOCP_WERROR=ON "$@" > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; exit 1; }
cmake --build "$dir" -j "$(nproc)"
