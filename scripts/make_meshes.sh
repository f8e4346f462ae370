#!/usr/bin/env bash
# Regenerates the shipped workpiece meshes in data/meshes/ (docs/surfaces.md).
set -euo pipefail
cd "$(dirname "$0")/.."
[[ -x build/bin/mfstudy ]] || bash scripts/build.sh
./build/bin/mfstudy make-mesh bumpy-plate --cells 60 --out data/meshes/bumpy_plate.off
