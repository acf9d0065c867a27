#!/usr/bin/env bash
# Installs every Debian package sphdrp needs (build, tests, benchmarks, Python bindings,
# plotting, notebooks). Idempotent: packages already present are skipped quickly.
# Runs apt-get as root, or through sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev libgsl-dev libnlopt-dev libnlopt-cxx-dev libfftw3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev libtomlplusplus-dev
  python3-dev pybind11-dev python3-pybind11
  python3-numpy python3-matplotlib python3-pytest
  python3-nbconvert python3-nbclient python3-nbformat python3-ipykernel jupyter-nbconvert jupyter-core
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
