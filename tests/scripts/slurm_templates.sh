#!/usr/bin/env bash
# The SLURM templates (scripts/slurm/) without a SLURM cluster: array tasks faked through the
# variables SLURM sets run sweep-array.sbatch here, merge.sbatch merges their folders, and the
# merged table must equal a single-process sweep byte for byte; a missing shard must be refused;
# submit-sweep.sh must submit the array and a merge that depends on it (a fake sbatch on PATH
# records the calls). Usage: slurm_templates.sh RCNAV_EXE SOURCE_DIR
set -euo pipefail
rcnav=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "slurm: FAIL: $*"; exit 1; }
sweep=(ch4.event.sinar --set data.steps=12000 --set reservoir.size=20 --quiet --grid reservoir.leak=0.5,0.6,0.7)

"$rcnav" --threads 1 sweep "${sweep[@]}" --out "$work/single" > /dev/null

# An array 1-2 (not zero-based): tasks 1 and 2 are shards 1/2 and 2/2.
for task in 1 2; do
  SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=2 SLURM_CPUS_PER_TASK=1 RCNAV=$rcnav \
    bash "$src/scripts/slurm/sweep-array.sbatch" "$work/sw" "${sweep[@]}" > /dev/null
done
[ -f "$work/sw-1/points.jsonl" ] && [ -f "$work/sw-2/points.jsonl" ] || fail "a shard folder is missing"
p1=$(wc -l < "$work/sw-1/points.jsonl") p2=$(wc -l < "$work/sw-2/points.jsonl")
[ "$((p1 + p2))" -eq 3 ] && [ "$p1" -ge 1 ] && [ "$p2" -ge 1 ] || fail "shards hold $p1 and $p2 of the 3 points"
RCNAV=$rcnav bash "$src/scripts/slurm/merge.sbatch" "$work/sw" 2 > /dev/null
cmp -s "$work/single/table.csv" "$work/sw/table.csv" || fail "merged table.csv differs from the single-process sweep"

# A missing shard: the merge job fails, naming what is missing.
rm -rf "$work/sw" "$work/sw-2"
if RCNAV=$rcnav bash "$src/scripts/slurm/merge.sbatch" "$work/sw" 2 > "$work/merge.out" 2>&1; then
  fail "merge with a missing shard succeeded"
fi
# A task outside its array is refused before any work.
if SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=2 RCNAV=$rcnav \
  bash "$src/scripts/slurm/sweep-array.sbatch" "$work/bad" "${sweep[@]}" > /dev/null 2>&1; then
  fail "task 5 of a 2-task array ran"
fi

# submit-sweep.sh: the array of N tasks, then the merge with afterok on the array's job id.
mkdir "$work/bin"
cat > "$work/bin/sbatch" <<'FAKE'
#!/usr/bin/env bash
echo "$*" >> "$SBATCH_LOG"
echo "$((1000 + $(wc -l < "$SBATCH_LOG")));cluster"
FAKE
chmod +x "$work/bin/sbatch"
PATH="$work/bin:$PATH" SBATCH_LOG="$work/sbatch.log" \
  bash "$src/scripts/slurm/submit-sweep.sh" 4 "$work/x" "${sweep[@]}" > "$work/submit.out"
first=$(sed -n 1p "$work/sbatch.log") second=$(sed -n 2p "$work/sbatch.log")
[[ "$first" == *"--array=0-3"*"sweep-array.sbatch $work/x ch4.event.sinar"* ]] || fail "array call: $first"
[[ "$second" == *"--dependency=afterok:1001 "*"merge.sbatch $work/x 4" ]] || fail "merge call: $second"
grep -q "merge job 1002" "$work/submit.out" || fail "submit output: $(cat "$work/submit.out")"
echo "slurm: ok"
