#!/usr/bin/env bash
# Installs the dependencies (scripts/deps.sh) and builds mfstudy in Release into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
