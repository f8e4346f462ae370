#!/usr/bin/env bash
#SBATCH --job-name=mfstudy-shard
# One array task: shard SLURM_ARRAY_TASK_ID of the study (mfstudy reads the
# task's place in its array itself). Arguments: MFSTUDY STUDY SHARDS_DIR.
# Submitted by scripts/slurm_study.sh; sbatch passes the arguments to this
# script as they are, no shell reads them again.
set -euo pipefail
mfstudy=$1 study=$2 shards=$3
exec "$mfstudy" run "$study" --out "$shards/shard-$SLURM_ARRAY_TASK_ID" -q \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
