#!/usr/bin/env bash
# Installs, builds (warnings are errors), and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
MFSTUDY_WERROR=ON bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
