#!/usr/bin/env bash
# Compares two `rcnav reproduce` (or `rcnav run`) output folders, for refactorings that must
# not change any result:
#   scripts/compare-tables.sh OLD NEW
# For every experiment folder (one holding table.csv) of OLD: table.csv must be byte-identical
# in NEW, and results.json equal once the fields that measure the run itself (wall_seconds,
# peak_rss_mb, "seconds" and "*_seconds" entries inside details, and result rows in seconds, unit "s") are
# removed; SVG figures must be byte-identical. Prints one line per difference and exits 1 if there is any, 0 if
# none, 2 on bad arguments. Needs python3 (for the JSON comparison).
set -euo pipefail
if [ $# -ne 2 ] || [ ! -d "$1" ] || [ ! -d "$2" ]; then
  echo "usage: scripts/compare-tables.sh OLD_DIR NEW_DIR (two existing output folders)" >&2
  exit 2
fi
old=$1 new=$2
status=0 compared=0
while IFS= read -r -d '' table; do
  dir=$(dirname "$table")
  rel=${dir#"$old"}
  rel=${rel#/}
  compared=$((compared + 1))
  if [ ! -f "$new/$rel/table.csv" ]; then
    echo "missing: $new/$rel/table.csv"; status=1; continue
  fi
  # Rows in seconds (unit "s", e.g. training time) measure the machine, not the result.
  if ! cmp -s <(grep -v '^[^,]*,[^,]*,s,' "$table") <(grep -v '^[^,]*,[^,]*,s,' "$new/$rel/table.csv"); then
    echo "differs: $rel/table.csv"
    diff <(grep -v '^[^,]*,[^,]*,s,' "$table") <(grep -v '^[^,]*,[^,]*,s,' "$new/$rel/table.csv") | head -20 || true
    status=1
  fi
  if [ -f "$dir/results.json" ]; then
    python3 - "$dir/results.json" "$new/$rel/results.json" "$rel" <<'PY' || status=1
import json, sys
def strip(x):
    if isinstance(x, dict) and x.get("unit") == "s" and "metric" in x:
        return None  # a row in seconds measures the machine
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items()
                if k not in ("wall_seconds", "peak_rss_mb", "seconds") and not k.endswith("_seconds")
                and not k.endswith("seconds_per_step") and k != "timings"}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
old, new, rel = sys.argv[1:]
try:
    a, b = strip(json.load(open(old))), strip(json.load(open(new)))
except FileNotFoundError as e:
    print(f"missing: {e.filename}"); sys.exit(1)
if a != b:
    keys = [k for k in set(a) | set(b) if a.get(k) != b.get(k)]
    print(f"differs: {rel}/results.json (keys {sorted(keys)})")
    sys.exit(1)
PY
  fi
  for svg in "$dir"/*.svg; do
    [ -e "$svg" ] || continue
    cmp -s "$svg" "$new/$rel/$(basename "$svg")" || { echo "differs: $rel/$(basename "$svg")"; status=1; }
  done
done < <(find "$old" -name table.csv -print0 | sort -z)
[ "$compared" -gt 0 ] || { echo "no table.csv under $old" >&2; exit 2; }
echo "compare-tables: $compared experiment folders, $([ $status -eq 0 ] && echo "all equal" || echo "DIFFERENCES")"
exit $status
