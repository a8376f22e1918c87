#!/usr/bin/env bash
# Sets up (missing Debian packages), builds and runs the whole test suite with CTest.
# OCP_SANITIZE=1 does the same in the sanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
dir=build
[ "${OCP_SANITIZE:-0}" = "1" ] && dir=build-sanitize
ctest --test-dir "$dir" -j "$(nproc)" --output-on-failure --timeout 900
