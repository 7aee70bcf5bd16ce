#!/usr/bin/env bash
# `tumbler run` killed with SIGKILL at a random moment after its first checkpoint, then resumed,
# must end bit for bit where an uninterrupted run ends; the killed run must leave no file that
# looks complete. Usage: resume_after_kill.sh TUMBLER CASE
set -euo pipefail
tumbler=$1 case=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$tumbler" run "$case" --out "$work/a.h5" --quiet --no-pictures > "$work/a.log"

"$tumbler" run "$case" --out "$work/b.h5" --quiet --no-pictures > "$work/b.log" &
pid=$!
while [ ! -f "$work/b.h5.ckpt" ]; do sleep 0.05; done
delay=$(awk -v s="$RANDOM" 'BEGIN { srand(s); printf "%.2f", 0.5 + 3 * rand() }')
sleep "$delay"
kill -9 "$pid" 2>/dev/null || { echo "FAIL: the run ended before it could be killed"; exit 1; }
wait "$pid" || true
echo "killed after the first checkpoint + ${delay} s"
[ ! -e "$work/b.h5" ] || { echo "FAIL: the killed run left a complete-looking b.h5"; exit 1; }
h5dump -a /complete "$work/b.h5.partial" | grep -q "(0): 0" || { echo "FAIL: partial file not marked incomplete"; exit 1; }

"$tumbler" run "$case" --out "$work/b.h5" --resume --quiet --no-pictures > "$work/b2.log"
h5dump -a /complete "$work/b.h5" | grep -q "(0): 1" || { echo "FAIL: resumed file not complete"; exit 1; }
# The drift tables and averaged trajectories are checked too where the run wrote them.
groups=(/series /snapshots /profiles)
for g in /drift /drift_early /drift_late /trajectories /trajectory_starts; do
  h5ls "$work/a.h5/${g#/}" > /dev/null 2>&1 && groups+=("$g")
done
for group in "${groups[@]}"; do
  h5diff "$work/a.h5" "$work/b.h5" "$group" "$group" > "$work/diff.txt" 2>&1 || {
    echo "FAIL: $group differs between the uninterrupted and the resumed run"; head -20 "$work/diff.txt"; exit 1; }
done
echo "resumed run is bit-identical to the uninterrupted one (${groups[*]})"
