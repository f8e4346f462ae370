# Sourced by scripts/slurm_study.sh and scripts/parallel_study.sh: reads their
# arguments STUDY OUT N [SHARDS_DIR] into study, out, n, shards (absolute
# paths), and mfstudy (MFSTUDY, else mfstudy on PATH, else build/bin/mfstudy);
# prints the calling script's usage (its header comment) and exits 2 on a
# wrong call.
usage_lines=$1
shift
if (($# < 3 || $# > 4)); then
  sed -n "$usage_lines" "$0" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
study=$(realpath "$1")
out=$(realpath -m "$2")
n=$3
shards=$(realpath -m "${4:-$out.shards}")
if ! [[ $n =~ ^[1-9][0-9]{0,5}$ ]]; then
  echo "$(basename "$0"): N must be a whole number >= 1, not '$n'" >&2
  exit 2
fi
mfstudy=$(realpath "${MFSTUDY:-$(command -v mfstudy || echo "$here/../build/bin/mfstudy")}")
mkdir -p "$shards"
