#!/usr/bin/env bash
# `tumbler run` killed with SIGKILL at a random moment after its first checkpoint, then resumed,
# must end bit for bit where an uninterrupted run ends; the killed run must leave no file that
# looks complete. With RESUME_CASE (the same case but for the cost-only keys, skin_mm and threads)
# the resumed part runs with those: it must still end bit for bit where CASE alone ends.
# With KILL_WHILE_SETTLING=1 the run is killed while it settles, after its first settling
# checkpoint and before its first rotation checkpoint. KILL_DELAY=S kills S seconds after the
# first checkpoint instead of a random 0.2-3.2 s (0: the checkpoint taken before rotation).
# Usage: [KILL_WHILE_SETTLING=1] [KILL_DELAY=S] resume_after_kill.sh TUMBLER CASE [RESUME_CASE]
set -euo pipefail
tumbler=$1 case=$2 resume_case=${3:-$2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$tumbler" run "$case" --out "$work/a.h5" --quiet --no-pictures > "$work/a.log"

"$tumbler" run "$case" --out "$work/b.h5" --quiet --no-pictures > "$work/b.log" &
pid=$!
if [ "${KILL_WHILE_SETTLING:-0}" == 1 ]; then
  first=$work/b.h5.settle.ckpt spread=1.5
else
  first=$work/b.h5.ckpt spread=3
fi
while [ ! -f "$first" ]; do
  kill -0 "$pid" 2>/dev/null || { echo "FAIL: the run ended without writing $(basename "$first")"; exit 1; }
  sleep 0.05
done
delay=${KILL_DELAY:-$(awk -v s="$RANDOM" -v w="$spread" 'BEGIN { srand(s); printf "%.2f", 0.2 + w * rand() }')}
sleep "$delay"
kill -9 "$pid" 2>/dev/null || { echo "FAIL: the run ended before it could be killed"; exit 1; }
wait "$pid" || true
if [ "${KILL_WHILE_SETTLING:-0}" == 1 ]; then
  [ ! -e "$work/b.h5.ckpt" ] || { echo "FAIL: killed after settling (a rotation checkpoint exists)"; exit 1; }
  echo "killed while settling, first settling checkpoint + ${delay} s"
else
  echo "killed after the first checkpoint + ${delay} s"
fi
[ ! -e "$work/b.h5" ] || { echo "FAIL: the killed run left a complete-looking b.h5"; exit 1; }
h5dump -a /complete "$work/b.h5.partial" | grep -q "(0): 0" || { echo "FAIL: partial file not marked incomplete"; exit 1; }

# Any other change is refused, and the partial run is left as it was.
sed 's/^restitution = .*/restitution = 0.8/' "$case" > "$work/other.toml"
before=$(md5sum < "$work/b.h5.partial")
if "$tumbler" run "$work/other.toml" --out "$work/b.h5" --resume --quiet --no-pictures > "$work/other.log" 2>&1; then
  echo "FAIL: a resume with another restitution was accepted"; exit 1
fi
grep -q "differs from the case this run was started with" "$work/other.log" || { echo "FAIL: unclear refusal:"; cat "$work/other.log"; exit 1; }
[ "$(md5sum < "$work/b.h5.partial")" == "$before" ] || { echo "FAIL: the refused resume changed the partial file"; exit 1; }

"$tumbler" run "$resume_case" --out "$work/b.h5" --resume --quiet --no-pictures > "$work/b2.log"
h5dump -a /complete "$work/b.h5" | grep -q "(0): 1" || { echo "FAIL: resumed file not complete"; exit 1; }
# The resumed file says which build continued it, and from when.
h5dump -a /resumed_by "$work/b.h5" | grep -q -E "at (t = .* s of rotation|settling stage [0-9]+, step [0-9]+)" ||
  { echo "FAIL: the resumed file does not record the build that resumed it"; exit 1; }
h5dump -a /resumed_by "$work/a.h5" > /dev/null 2>&1 && { echo "FAIL: an uninterrupted run claims a resume"; exit 1; }
if [ "$resume_case" != "$case" ]; then
  grep -q "resuming with skin" "$work/b2.log" || { echo "FAIL: the resumed run did not take the new skin"; cat "$work/b2.log"; exit 1; }
fi
bash "$(dirname "$0")/same_run.sh" "$work/a.h5" "$work/b.h5" "resumed run"
