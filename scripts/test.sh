#!/usr/bin/env bash
# Installs, builds (scripts/build.sh: the build scripts/reproduce.sh makes, so
# either runs after the other without building again), and runs every test
# through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# The tests' temporary files in a folder of this run's own (std's
# temp_directory_path reads TMPDIR, GoogleTest's TempDir TEST_TMPDIR): a
# second test run on the machine cannot clobber them.
TMPDIR=$(mktemp -d)
export TMPDIR TEST_TMPDIR=$TMPDIR
trap 'rm -rf "$TMPDIR"' EXIT
ctest --test-dir build --output-on-failure -j "$(nproc)"
