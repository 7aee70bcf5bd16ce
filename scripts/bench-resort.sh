#!/usr/bin/env bash
# Cost of the memory order (docs/performance.md, "How the fast path works, and why"): `tumbler bench
# --scene loose --order-study` on beds of radius R (settled SETTLE s, WARMUP steps of rotation
# without re-sorting), then 3 rounds of STEPS steps in each order: sorted by x (the build's),
# shuffled, re-sorted (interleaved: the bed's cost drifts as it moves).
# PAUSE=1 stops the background study (out/study/tumbler) only while the orders are measured,
# at most 170 s, and always resumes it. Usage: RADII="0.035 0.1" STEPS="3000 500" bash scripts/bench-resort.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tumbler="${TUMBLER:-$here/build/release/app/tumbler}"
read -r -a radii <<< "${RADII:-0.035 0.1}"
read -r -a steps <<< "${STEPS:-3000 500}"
paused=0
resume() { if ((paused)); then pkill -CONT -f out/study/tumbler || true; paused=0; fi; }
trap resume EXIT
for k in "${!radii[@]}"; do
  log=$(mktemp)
  flock /tmp/tumbler-build.lock "$tumbler" bench --scene loose --radius "${radii[$k]}" --settle "${SETTLE:-0.05}" \
    --warmup "${WARMUP:-3000}" --resort 0 --steps "${steps[$k]}" --repeat 3 --threads 1 --order-study \
    >/dev/null 2>"$log" &
  pid=$!
  while kill -0 "$pid" 2>/dev/null && ! grep -q "order study starts" "$log"; do sleep 1; done
  if [[ "${PAUSE:-0}" == 1 ]]; then pkill -STOP -f out/study/tumbler || true; paused=1; fi
  for ((t = 0; t < 170; ++t)); do
    grep -q "order study ends" "$log" || ! kill -0 "$pid" 2>/dev/null && break
    sleep 1
  done
  resume
  wait "$pid" || true
  echo "R = ${radii[$k]} m, 3 rounds of ${steps[$k]} steps per order:"
  grep -E "particles|round|order|re-sort" "$log" | grep -v "study" || true
  rm -f "$log"
done
