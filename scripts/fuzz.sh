#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer and
# UndefinedBehaviorSanitizer on) into build-fuzz/ and runs each on a copy of
# its corpus in tests/fuzz/corpus/: a fixed seed and a fixed number of inputs,
# so that every run tries the same inputs (about a minute each here), with
# SECONDS as a guard. Exit 0 when no fuzzer found anything.
# Usage: scripts/fuzz.sh [SECONDS_PER_FUZZER] (default 300)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
declare -A runs=([study_reader]=100000 [contact_log]=200000 [urdf]=80000 [mesh]=100000
                 [cache_entry]=30000 [shard_header]=30000)
bash scripts/deps.sh
# float-cast-overflow is off: CGAL 5.5's OFF scanner casts a negative count to
# an unsigned one (File_scanner_OFF.h:751) on malformed files, a defect of the
# library found by mesh_fuzz that our code cannot reach around.
# Eigen's allocator as in Debian's static libceres.a (built without a
# sanitizer): under AddressSanitizer Eigen would otherwise switch our units to
# its hand-made aligned allocator, and the linker mixes the two (a buffer from
# one freed by the other). glibc's and ASan's malloc align to 16 bytes.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=float-cast-overflow -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DMFSTUDY_FUZZ=ON -DMFSTUDY_BUILD_TESTS=OFF -DMFSTUDY_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target study_reader_fuzz contact_log_fuzz urdf_fuzz mesh_fuzz \
  cache_entry_fuzz shard_header_fuzz
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for name in study_reader contact_log urdf mesh cache_entry shard_header; do
  corpus="$work/$name"
  cp -r "tests/fuzz/corpus/$name" "$corpus"
  echo "fuzz: $name, ${runs[$name]} inputs" >&2
  # Third-party libraries (Mesa, urdfdom) keep allocations until exit.
  ASAN_OPTIONS=detect_leaks=0 "build-fuzz/bin/${name}_fuzz" "$corpus" \
    -seed=1 -runs="${runs[$name]}" -max_total_time="$seconds" -timeout=20 \
    -rss_limit_mb=4096 \
    -print_final_stats=1 -artifact_prefix="$work/" 2>"$work/$name.log" || {
    tail -n 60 "$work/$name.log" >&2
    echo "fuzz: $name found a failure (above)" >&2
    exit 1
  }
  grep -E "stat::number_of_executed_units|Done" "$work/$name.log" >&2 || true
done
rm -rf /tmp/mfstudy_urdf_fuzz.* /tmp/mfstudy_mesh_fuzz.* /tmp/mfstudy_cache_fuzz.* \
  /tmp/mfstudy_shard_fuzz.*
echo "fuzz: no finding"
