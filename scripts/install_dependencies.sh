#!/usr/bin/env bash
# Installs the Debian packages idlearn builds, tests and plots with (uses sudo when not root); Slurm and
# munge are for the one-node cluster test of scripts/slurm_sweep.sh (docs/cluster_sweeps.md).
set -euo pipefail
packages=(
  build-essential cmake git clang-format
  libsimbody-dev libeigen3-dev libsundials-dev libceres-dev liburdfdom-dev
  libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib
  slurmctld slurmd slurm-client munge
)
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${packages[@]}"
