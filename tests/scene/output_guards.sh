#!/usr/bin/env bash
# What no run may do to a user's files (docs/reliability.md), with the real front end:
# (1) a second run on the output of a running one is refused (the lock), also with --force, and
#     the first run is left intact and resumable; (2) a missing output folder is created;
# (3) --stop-after also bounds the pour of a bed placed in stages, and then writes nothing;
# (4) a case too big for this machine's memory is refused before anything is allocated or
#     written, naming what it needs and the keys that drive it.
# Usage: output_guards.sh TUMBLER CASE   (CASE settles for seconds: resume-settling.toml)
set -euo pipefail
tumbler=$1 case=$2
work=$(mktemp -d)
trap 'kill "${first:-}" 2>/dev/null || true; rm -rf "$work"' EXIT

# (1) and (2): the first run writes into a folder that does not exist yet.
"$tumbler" run "$case" --out "$work/new/folder/a.h5" --quiet --no-pictures > "$work/first.log" 2>&1 &
first=$!
# Its first settling checkpoint comes after 1 s of wall time (output.checkpoint_wall_s).
for ((k = 0; k < 600; ++k)); do [[ -f $work/new/folder/a.h5.settle.ckpt ]] && break; sleep 0.1; done
[[ -f $work/new/folder/a.h5.settle.ckpt ]] || { echo "FAIL: the first run never wrote a checkpoint"; cat "$work/first.log"; exit 1; }
for mode in "" --force --resume; do
  if "$tumbler" run "$case" --out "$work/new/folder/a.h5" $mode --quiet --no-pictures > "$work/second.log" 2>&1; then
    echo "FAIL: a second run ($mode) on a running run's output was not refused"; cat "$work/second.log"; exit 1
  fi
  grep -q "is being written by another tumbler process" "$work/second.log" ||
    { echo "FAIL: the second run ($mode) was refused for another reason:"; cat "$work/second.log"; exit 1; }
done
kill -9 "$first"
wait "$first" 2>/dev/null || true
first=
status=0
"$tumbler" run "$case" --out "$work/new/folder/a.h5" --resume --stop-after 0.5 --quiet --no-pictures > "$work/resume.log" 2>&1 || status=$?
((status == 0 || status == 3)) ||
  { echo "FAIL: the first run did not resume after the refused ones:"; cat "$work/resume.log"; exit 1; }
[[ ! -e $work/new/folder/a.h5.lock ]] || { echo "FAIL: the lock outlived its run"; exit 1; }

# (3) a 60 % fill is poured in stages: a stop during the pour leaves nothing behind.
mkdir -p "$work/pour"
status=0
"$tumbler" run "$case" --set tumbler.fill=0.6 --out "$work/pour/p.h5" --stop-after 0.0001 --quiet > "$work/pour.log" 2>&1 || status=$?
((status == 3)) || { echo "FAIL: a run stopped while pouring exited with $status, not 3:"; cat "$work/pour.log"; exit 1; }
grep -q "while pouring the loose bed" "$work/pour.log" || { echo "FAIL: not stopped while pouring:"; cat "$work/pour.log"; exit 1; }
[[ -z $(ls -A "$work/pour") ]] || { echo "FAIL: a run stopped while pouring left files: $(ls -A "$work/pour")"; exit 1; }
for bad in 0 -1 nan; do
  if "$tumbler" run "$case" --out "$work/pour/p.h5" --stop-after "$bad" --quiet > "$work/bad.log" 2>&1; then
    echo "FAIL: --stop-after $bad was accepted"; exit 1
  fi
  grep -q -- "--stop-after" "$work/bad.log" || { echo "FAIL: --stop-after $bad refused without naming it:"; cat "$work/bad.log"; exit 1; }
done

# (4) R = 1 m of 0.1 and 0.2 mm particles: about 10^12 particles.
mkdir -p "$work/big"
if "$tumbler" run "$case" --set tumbler.radius_m=1.0 --set particles.small.d_mm=0.1 --set particles.large.d_mm=0.2 \
     --out "$work/big/b.h5" --quiet > "$work/big.log" 2>&1; then
  echo "FAIL: a case of 10^12 particles was not refused"; exit 1
fi
grep -q "needs about .* of memory .* available; the largest part is driven by the particle count (tumbler.radius_m" "$work/big.log" ||
  { echo "FAIL: the refusal does not say what is needed and why:"; cat "$work/big.log"; exit 1; }
if "$tumbler" run "$case" --set tumbler.rpm=1e-7 --out "$work/big/b.h5" --quiet > "$work/slow.log" 2>&1; then
  echo "FAIL: rpm = 1e-7 (a turn of trajectory samples beyond any memory) was not refused"; exit 1
fi
grep -q "driven by tumbler.rpm" "$work/slow.log" || { echo "FAIL: the rpm refusal does not name tumbler.rpm:"; cat "$work/slow.log"; exit 1; }
[[ -z $(ls -A "$work/big") ]] || { echo "FAIL: a refused case left files: $(ls -A "$work/big")"; exit 1; }
echo "output guards hold: lock, folder, stop while pouring, memory"
