#!/usr/bin/env bash
# Builds mfstudy and runs the controller benchmarks on one core, writing
# Google Benchmark's JSON to out/bench/benchmarks.json. Extra arguments go to
# the benchmark binary (e.g. --benchmark_filter=n7). Ends with a table of the
# medians.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out/bench
core=$(( $(nproc) - 1 ))
taskset -c "$core" ./build/bin/controller_bench \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out=out/bench/benchmarks.json --benchmark_out_format=json "$@"
# The medians, one line per benchmark (per_tick: a closed-loop run's time per
# control tick; rnn/study_qps: the median and mean of one solve, heap
# allocations per solve, distance from CGAL's optimum).
jq -r '.benchmarks[] | select(.aggregate_name == "median")
  | [.run_name, (.real_time | tostring) + " " + .time_unit,
     (if .per_tick then "per_tick " + ((.per_tick * 1e6 * 100 | round) / 100 | tostring) + " us"
      elif .solve_median_us then "solve median " + (.solve_median_us | tostring)
        + " us, mean " + (.solve_mean_us | tostring) + " us, mallocs "
        + (.mallocs_per_solve | tostring) + ", gap " + (.gap_vs_exact | tostring)
      else "" end)]
  | @tsv' out/bench/benchmarks.json
