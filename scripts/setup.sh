#!/usr/bin/env bash
# Installs the Debian packages the build needs, only when some are missing.
# Non-interactive and idempotent: a second run with everything present returns at once.
set -euo pipefail

PACKAGES=(
  cmake g++ pkg-config make git
  libtorch-dev libopenblas0-pthread
  libopencv-dev libeigen3-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev libcli11-dev libssl-dev
  libdeflate-dev
  libdnnl-dev
  clang libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy
  parallel
  slurm-wlm munge
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "setup: done"
