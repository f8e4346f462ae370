#!/usr/bin/env bash
# Compares two `mfstudy run` output folders: every run CSV and resolved config
# byte for byte, and results.json with its wall-clock keys (wall_s,
# report_wall_s, study_wall_s) removed. Exit 0 when identical, 1 otherwise.
# Usage: scripts/compare_outputs.sh OUT_A OUT_B
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: $0 OUT_A OUT_B" >&2; exit 2; }
a=$1 b=$2
status=0
if ! diff -r "$a/runs" "$b/runs" >/dev/null || ! diff -r "$a/config" "$b/config" >/dev/null; then
  diff -rq "$a/runs" "$b/runs" || true
  diff -rq "$a/config" "$b/config" || true
  status=1
fi
strip='walk(if type == "object" then del(.wall_s, .report_wall_s, .study_wall_s) else . end)'
if ! diff <(jq -S "$strip" "$a/results.json") <(jq -S "$strip" "$b/results.json") >/dev/null; then
  echo "results.json differs (wall times aside):" >&2
  diff <(jq -S "$strip" "$a/results.json") <(jq -S "$strip" "$b/results.json") | head -20 >&2 || true
  status=1
fi
if ((status == 0)); then
  echo "identical: $(find "$a/runs" -name '*.csv' | wc -l) CSVs, $(find "$a/config" -name '*.json' | wc -l) configs, results.json (wall times aside)"
fi
exit $status
