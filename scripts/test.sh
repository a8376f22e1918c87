#!/usr/bin/env bash
# Sets up (missing Debian packages), builds and runs the whole test suite with CTest.
# OCP_SANITIZE=1 does the same in the sanitizer build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
dir=build
exclude=()
if [ "${OCP_SANITIZE:-0}" = "1" ]; then
  dir=build-sanitize
  # Leaks inside system libraries we cannot fix (each named with its reason in the file).
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
  # The longest closed-loop / multi-solver runs (minutes under the sanitizers) repeat code
  # paths the other tests cover; they run in the Release suite.
  exclude=(-E "SwitchingTime.PddpAndIpoptAgreeOnEveryStoTask|AdaptiveMpc.WrongModelFailsJointPddpAndOracleSucceed")
fi
ctest --test-dir "$dir" -j "$(nproc)" --output-on-failure --timeout 900 "${exclude[@]}"
