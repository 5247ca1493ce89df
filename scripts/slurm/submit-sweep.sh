#!/usr/bin/env bash
# Submits an rcnav sweep as a SLURM job array of N shards and a merge job that starts when
# every shard has succeeded (docs/cluster.md):
#   scripts/slurm/submit-sweep.sh N OUT ID --grid key=v1,v2 [sweep options]
# Prints the two job ids. Extra sbatch options (partition, account) go in SBATCH_* variables,
# e.g. SBATCH_PARTITION=cpu.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 3 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: submit-sweep.sh N OUT ID [sweep options]   (N shards, N >= 1)" >&2
  exit 2
fi
n=$1 out=$2
shift 2
array=$(sbatch --parsable --array="0-$((n - 1))" "$here/sweep-array.sbatch" "$out" "$@")
array=${array%%;*}  # --parsable prints "jobid[;cluster]"
merge=$(sbatch --parsable --dependency="afterok:$array" "$here/merge.sbatch" "$out" "$n")
merge=${merge%%;*}
echo "sweep array job $array ($n shards into $out-1 .. $out-$n), merge job $merge into $out"
