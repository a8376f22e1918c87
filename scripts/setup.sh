#!/usr/bin/env bash
# Installs the Debian packages ocpbench needs, and only those that are missing.
# Idempotent: when everything is present it does not touch apt at all (well under a second).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  coinor-libipopt-dev    # Ipopt 3.11 with MUMPS (transcription baseline)
  libsuitesparse-dev     # CHOLMOD/UMFPACK/LDL for the sparse SQP, and Ceres' sparse solvers
  libnlopt-cxx-dev       # reduced-space SLSQP / bilevel baselines
  libeigen3-dev          # linear algebra everywhere
  libceres-dev           # ceres::Jet for derivatives; MHE least squares
  libgtest-dev           # tests
  libbenchmark-dev       # micro-benchmarks
  libcli11-dev           # the ocpbench command line
  python3-matplotlib libmujoco-dev     # plots, run with /usr/bin/python3
  clang                  # libFuzzer targets (scripts/fuzz.sh)
  slurmctld slurmd slurm-client slurm-wlm-basic-plugins munge  # the Slurm test's private cluster (tests/slurm/)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
