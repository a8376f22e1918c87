#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz: plan parser, --set settings, result CSV reader) with
# clang + ASan + UBSan into build-fuzz/ and runs each, from the seed corpus under tests/fuzz/corpus
# (copied: the seeds stay as committed), until it has run the given number of inputs:
#   bash scripts/fuzz.sh              # 20000 inputs per target (what CI runs, about a minute)
#   bash scripts/fuzz.sh 5000000      # a long run
# A crash stops with the input saved as build-fuzz/crash-* and a non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-20000}"
bash scripts/setup.sh
CXX=clang++ cmake -S tests/fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo > build-fuzz.configure.log 2>&1 ||
  { cat build-fuzz.configure.log; exit 1; }
cmake --build build-fuzz -j "$(nproc)"
for target in plan setting csv; do
  corpus="build-fuzz/corpus-$target"
  mkdir -p "$corpus"
  cp -n tests/fuzz/corpus/$target/* "$corpus"/
  echo "fuzz: ${target}_fuzzer, $runs inputs"
  (cd build-fuzz && "./${target}_fuzzer" -runs="$runs" -max_len=65536 "corpus-$target" 2>&1 |
    { grep -E "^Done|ERROR|SUMMARY|crash-" || true; })
done
echo "fuzz: no crash"
