#!/usr/bin/env bash
# Installs the dependencies (scripts/deps.sh) and builds mfstudy in Release into build/.
# MFSTUDY_WERROR=ON turns warnings into errors (scripts/test.sh sets it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMFSTUDY_WERROR="${MFSTUDY_WERROR:-OFF}" >/dev/null
cmake --build build -j "$(nproc)"
