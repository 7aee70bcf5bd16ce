#!/usr/bin/env bash
# Two run files hold the same run, bit for bit: /series, /snapshots, /profiles, and the drift
# tables and averaged trajectories where A has them (h5diff). Used by the resume tests.
# Usage: same_run.sh A.h5 B.h5 WHAT   (WHAT names B in the messages, e.g. "resumed run")
set -euo pipefail
a=$1 b=$2 what=$3
diff_out=$(mktemp)
trap 'rm -f "$diff_out"' EXIT
groups=(/series /snapshots /profiles)
for g in /drift /drift_early /drift_late /drift_state /trajectories /trajectory_starts; do
  h5ls "$a/${g#/}" > /dev/null 2>&1 && groups+=("$g")
done
for group in "${groups[@]}"; do
  h5diff "$a" "$b" "$group" "$group" > "$diff_out" 2>&1 || {
    echo "FAIL: $group differs between the uninterrupted and the $what"; head -20 "$diff_out"; exit 1; }
done
echo "$what is bit-identical to the uninterrupted one (${groups[*]})"
