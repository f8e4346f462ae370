#!/usr/bin/env bash
# Builds mfstudy and runs the controller benchmarks on one core, writing
# Google Benchmark's JSON to out/bench/benchmarks.json. Extra arguments go to
# the benchmark binary (e.g. --benchmark_filter=n7).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out/bench
core=$(( $(nproc) - 1 ))
taskset -c "$core" ./build/bin/controller_bench \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out=out/bench/benchmarks.json --benchmark_out_format=json "$@"
