#!/usr/bin/env bash
# Builds the whole project and its tests with AddressSanitizer and
# UndefinedBehaviorSanitizer (g++) into build-asan/, each file compiled alone
# (no unity build: a file that lacks an include fails here), and runs every
# test under them (the mutation test, which builds its own mutants, and the
# sharded-study script tests, which test orchestration and would stand up a
# cluster again, aside).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
# Eigen's allocator as in Debian's static libceres.a (built without a
# sanitizer): under AddressSanitizer Eigen would otherwise switch our units to
# its hand-made aligned allocator, and the linker mixes the two (a buffer from
# one freed by the other). glibc's and ASan's malloc align to 16 bytes.
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
# No Python module: an instrumented one cannot load into Debian's
# uninstrumented interpreter (its test is reported skipped, saying so).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DMFSTUDY_UNITY_BUILD=OFF -DMFSTUDY_PYTHON=OFF >/dev/null
cmake --build build-asan -j "$(nproc)"
# Third-party libraries (Mesa's llvmpipe, urdfdom) keep allocations until exit:
# leaks are not what this run looks for.
# The tests' temporary files in a folder of this run's own (std's
# temp_directory_path reads TMPDIR, GoogleTest's TempDir TEST_TMPDIR): a
# second test run on the machine cannot clobber them.
TMPDIR=$(mktemp -d)
export TMPDIR TEST_TMPDIR=$TMPDIR
trap 'rm -rf "$TMPDIR"' EXIT
ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E '^(qp_assembly_mutation_test|parallel_study_test|slurm_study_test)$'
