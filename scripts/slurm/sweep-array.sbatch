#!/usr/bin/env bash
# One shard of an rcnav sweep per SLURM array task (docs/cluster.md).
#   sbatch --array=0-3 scripts/slurm/sweep-array.sbatch OUT ID --grid key=v1,v2 [sweep options]
# Task i of the array runs `rcnav sweep ID ... --shard K/N --out OUT-K` with K = i - min + 1 and N
# the array's task count, so any contiguous array (0-3, 1-4) gives shards 1..N. The shards are
# disjoint and cover the grid; merge them with merge.sbatch (submit-sweep.sh chains both).
#SBATCH --job-name=rcnav-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=rcnav-sweep-%A_%a.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-(N-1) sweep-array.sbatch OUT ID [sweep options]" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not an array task (submit with sbatch --array=...)}"
: "${SLURM_ARRAY_TASK_COUNT:?not an array task}"
out=$1
shift
first=${SLURM_ARRAY_TASK_MIN:-0}
k=$((SLURM_ARRAY_TASK_ID - first + 1))
n=$SLURM_ARRAY_TASK_COUNT
if [ "$k" -lt 1 ] || [ "$k" -gt "$n" ]; then
  echo "sweep-array: task $SLURM_ARRAY_TASK_ID is outside the array's $n tasks from $first (use a contiguous --array)" >&2
  exit 2
fi
# RCNAV: the rcnav executable (default: the one on PATH). Threads: the task's CPUs.
exec "${RCNAV:-rcnav}" --threads "${SLURM_CPUS_PER_TASK:-0}" sweep "$@" --shard "$k/$n" --out "$out-$k"
