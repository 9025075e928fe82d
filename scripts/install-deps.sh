#!/usr/bin/env bash
# Installs the system packages LCHF Studio needs, from Debian 12's archive only.
# Idempotent: a second run on a machine that has everything returns in about a second.
#   --cluster  also a single-node Slurm's (slurmctld, slurmd, the client, munge), for the
#              cluster test (make test-cluster); the daemons are not started or enabled here.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config
  # core libraries
  libeigen3-dev libopencv-dev libopencv-contrib-dev libassimp-dev libpcl-dev
  nlohmann-json3-dev libcli11-dev libtbb-dev zlib1g-dev
  # GUI
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-charts-dev qt6-svg-dev libvtk9-dev
  libgl-dev
  # tests and benchmarks; clang and its libFuzzer runtime for the fuzz targets (make fuzz)
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth clang libclang-rt-14-dev
)

if [ "${1:-}" = "--cluster" ]; then
  PACKAGES+=(slurmctld slurmd slurm-client munge)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
