#!/usr/bin/env bash
# scripts/parallel_study.sh: three shards of a four-run study under GNU
# parallel, merged, equal the study run whole.
#   tests/scripts/parallel_study_test.sh MFSTUDY
set -euo pipefail
command -v parallel >/dev/null || { echo "SKIP: GNU parallel is not installed"; exit 77; }
export MFSTUDY=$1
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
source "$here/sharded_study.sh"
make_study
bash "$here/../../scripts/parallel_study.sh" "$WORK/study.json" "$WORK/merged" 3
for k in 1 2 3; do
  [ "$(jq -c .shard "$WORK/merged.shards/shard-$k/results.json")" = "{\"k\":$k,\"n\":3}" ]
done
expect_equal_to_whole "$WORK/merged"
echo "parallel_study_test: the merged shards equal the whole study"
