#!/usr/bin/env bash
# Installs, builds, and runs the default study (data/studies/paper.json) into
# out/paper/. Extra arguments go to `mfstudy run`, e.g. --jobs 2 or --quiet.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/bin/mfstudy run data/studies/paper.json --out out/paper "$@"
