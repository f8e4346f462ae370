#!/usr/bin/env bash
# Runs a study on a Slurm cluster: a job array of N tasks, one shard each, then
# a merge job that starts when all of them have ended (docs/studies.md,
# "Shards on Slurm and GNU parallel").
#
#   scripts/slurm_study.sh STUDY OUT N [SHARDS_DIR]
#
# The shards' outputs and the jobs' logs go to SHARDS_DIR (default OUT.shards),
# the merged study to OUT. MFSTUDY names the program (default: mfstudy on PATH,
# else build/bin/mfstudy). Anything else for sbatch (partition, time limit,
# CPUs per task) through its own environment variables: SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SLURM_CPUS_PER_TASK, ... Prints the two job ids.
set -euo pipefail
source "$(dirname "$0")/sharded_args.sh" "2,12p" "$@"
array=$(sbatch --parsable --array="1-$n" -o "$shards/slurm-%A_%a.log" \
  "$here/slurm/shard.sbatch" "$mfstudy" "$study" "$shards")
array=${array%%;*}  # "id;cluster" on a federated cluster
# afterany: a shard with a failed run still publishes (exit 1); merge refuses
# a shard that is missing.
merge=$(sbatch --parsable --dependency="afterany:$array" \
  -o "$shards/slurm-%j-merge.log" \
  "$here/slurm/merge.sbatch" "$mfstudy" "$shards" "$n" "$out")
echo "$array ${merge%%;*}"
