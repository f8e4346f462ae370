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
if (($# < 3 || $# > 4)); then
  sed -n '2,13p' "$0" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
study=$(realpath "$1")
out=$(realpath -m "$2")
n=$3
shards=$(realpath -m "${4:-$out.shards}")
if ! [[ $n =~ ^[1-9][0-9]{0,5}$ ]]; then
  echo "slurm_study.sh: N must be a whole number >= 1, not '$n'" >&2
  exit 2
fi
mfstudy=${MFSTUDY:-$(command -v mfstudy || echo "$here/../build/bin/mfstudy")}
mfstudy=$(realpath "$mfstudy")
mkdir -p "$shards"
array=$(sbatch --parsable --array="1-$n" -o "$shards/slurm-%A_%a.log" \
  "$here/slurm/shard.sbatch" "$mfstudy" "$study" "$shards")
array=${array%%;*}  # "id;cluster" on a federated cluster
# afterany: a shard with a failed run still publishes (exit 1); merge refuses
# a shard that is missing.
merge=$(sbatch --parsable --dependency="afterany:$array" \
  -o "$shards/slurm-%j-merge.log" \
  "$here/slurm/merge.sbatch" "$mfstudy" "$shards" "$n" "$out")
echo "$array ${merge%%;*}"
