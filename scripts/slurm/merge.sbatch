#!/usr/bin/env bash
#SBATCH --job-name=mfstudy-merge
# After the array: merges its N shards into one output.
# Arguments: MFSTUDY SHARDS_DIR N OUT. Submitted by scripts/slurm_study.sh.
set -euo pipefail
mfstudy=$1 shards=$2 n=$3 out=$4
dirs=()
for ((k = 1; k <= n; k++)); do dirs+=("$shards/shard-$k"); done
exec "$mfstudy" merge "${dirs[@]}" --out "$out" -q \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
