#!/usr/bin/env bash
# `tumbler run --stop-after S`, resumed with --resume --stop-after S until the run completes,
# must end bit for bit where one uninterrupted run ends; it must stop while settling as well as
# while rotating (a bed too big to settle in one sitting settles in chunks:
# scripts/settle-bed.sh), and every stopped run must leave a checkpoint and no file that looks
# complete.
# Usage: stop_after_resume.sh TUMBLER CASE [STOP_SECONDS]   (default 1; CASE settles for seconds)
set -euo pipefail
tumbler=$1 case=$2 stop=${3:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$tumbler" run "$case" --out "$work/a.h5" --quiet --no-pictures > "$work/a.log"

resume=(--force) settling=0 rotating=0 stopped_at=
for ((n = 1; n <= 200; ++n)); do
  log=$work/b$n.log
  status=0
  "$tumbler" run "$case" --out "$work/b.h5" "${resume[@]}" --stop-after "$stop" --quiet --no-pictures > "$log" || status=$?
  # Exit status: 0 finished, 3 stopped and resumable, anything else a failure.
  if [[ -f $work/b.h5 ]]; then
    ((status == 0)) || { echo "FAIL: run $n finished with exit status $status"; exit 1; }
  else
    ((status == 3)) || { echo "FAIL: run $n stopped with exit status $status, not 3"; cat "$log"; exit 1; }
  fi
  resume=(--resume)
  # A run stopped while settling is resumed where it stopped, not at an older checkpoint.
  if [[ -n $stopped_at ]]; then
    grep -q "^resuming .* $stopped_at" "$log" || { echo "FAIL: run $n did not resume $stopped_at:"; cat "$log"; exit 1; }
  fi
  stopped_at=
  [[ -f $work/b.h5 ]] && break
  h5dump -a /complete "$work/b.h5.partial" | grep -q "(0): 0" || { echo "FAIL: stopped run $n not marked incomplete"; exit 1; }
  if grep -q "s wall while settling (stage" "$log"; then
    [[ -f $work/b.h5.settle.ckpt ]] || { echo "FAIL: run $n stopped while settling without a checkpoint"; exit 1; }
    stopped_at=$(grep -o "while settling (stage [0-9]*, step [0-9]*)" "$log" | tail -1)
    settling=$((settling + 1))
  elif grep -q "s wall at t = .* resume with --resume" "$log"; then
    [[ -f $work/b.h5.ckpt ]] || { echo "FAIL: run $n stopped while rotating without a checkpoint"; exit 1; }
    rotating=$((rotating + 1))
  else
    echo "FAIL: run $n neither completed nor said where it stopped:"; cat "$log"; exit 1
  fi
done
[[ -f $work/b.h5 ]] || { echo "FAIL: not complete after 200 resumes"; exit 1; }
echo "completed after $n runs: $settling stopped while settling, $rotating while rotating"
((settling > 0)) || { echo "FAIL: --stop-after $stop never stopped the settle"; exit 1; }
((rotating > 0)) || { echo "FAIL: --stop-after $stop never stopped the rotation"; exit 1; }
h5dump -a /complete "$work/b.h5" | grep -q "(0): 1" || { echo "FAIL: resumed file not complete"; exit 1; }
bash "$(dirname "$0")/same_run.sh" "$work/a.h5" "$work/b.h5" "stopped-and-resumed run"
