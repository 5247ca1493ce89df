#!/usr/bin/env bash
# Merges the N shard folders OUT-1 .. OUT-N of sweep-array.sbatch into OUT (docs/cluster.md).
#   sbatch --dependency=afterok:JOB scripts/slurm/merge.sbatch OUT N
# rcnav merge refuses to merge when a point of the grid is missing (a failed or unfinished
# shard), naming the missing points; the table is byte-identical to a single-process sweep.
#SBATCH --job-name=rcnav-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=rcnav-merge-%j.out
set -euo pipefail
if [ $# -ne 2 ] || ! [[ "$2" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: sbatch merge.sbatch OUT N (N shard folders OUT-1 .. OUT-N)" >&2
  exit 2
fi
out=$1 n=$2
shards=()
for ((k = 1; k <= n; k++)); do shards+=("$out-$k"); done
exec "${RCNAV:-rcnav}" merge "${shards[@]}" --out "$out"
