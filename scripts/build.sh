#!/usr/bin/env bash
# Installs the dependencies (scripts/deps.sh) and builds mfstudy and its tests
# in Release into build/, warnings as errors. scripts/reproduce.sh and
# scripts/test.sh both build with it, with the same configuration, so one
# build serves both (MFSTUDY_WERROR=OFF turns the errors back into warnings).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMFSTUDY_WERROR="${MFSTUDY_WERROR:-ON}" >/dev/null
cmake --build build -j "$(nproc)"
