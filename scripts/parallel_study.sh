#!/usr/bin/env bash
# Runs a study as N shards with GNU parallel on this machine, then merges them
# (docs/studies.md, "Shards on Slurm and GNU parallel"). The same as the
# one-liner
#   parallel -q mfstudy run STUDY --shard {}/N --out SHARDS/shard-{} -q ::: $(seq N) &&
#     mfstudy merge SHARDS/shard-{1..N} --out OUT
#
#   scripts/parallel_study.sh STUDY OUT N [SHARDS_DIR]
#
# SHARDS_DIR defaults to OUT.shards; MFSTUDY names the program (default:
# mfstudy on PATH, else build/bin/mfstudy); JOBS the shards run at once
# (default: the number of CPUs).
set -euo pipefail
source "$(dirname "$0")/sharded_args.sh" "2,13p" "$@"
# -q quotes the command's words: paths reach mfstudy as they are. A shard with
# a failed run exits 1 but is published; merge refuses a missing shard.
parallel --will-cite -q -j "${JOBS:-$(nproc)}" \
  "$mfstudy" run "$study" --shard "{}/$n" --out "$shards/shard-{}" -q --jobs 1 \
  ::: $(seq "$n") || true
dirs=()
for ((k = 1; k <= n; k++)); do dirs+=("$shards/shard-$k"); done
exec "$mfstudy" merge "${dirs[@]}" --out "$out" -q
