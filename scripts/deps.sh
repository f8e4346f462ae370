#!/usr/bin/env bash
# Installs the Debian 12 packages mfstudy needs to build, test and report.
# Idempotent: packages already present are skipped, so repeated runs cost ~1 s.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache
  libsimbody-dev libeigen3-dev libceres-dev libcgal-dev
  libosmesa6-dev libglu1-mesa-dev libpng-dev zlib1g-dev libssl-dev libfreetype-dev libfontconfig-dev
  nlohmann-json3-dev liburdfdom-dev libconsole-bridge-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox fonts-dejavu-core libgif-dev chromium jq
  slurm-wlm slurm-client munge parallel
  clang libclang-rt-14-dev
  liborocos-kdl-dev libkdl-parser-dev
  libmujoco-dev libqhull-dev  # Debian's MuJoCo CMake config names qhull's headers
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "deps: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
