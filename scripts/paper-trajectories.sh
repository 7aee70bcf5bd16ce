#!/usr/bin/env bash
# Paper-scale averaged trajectories (issue 6 item 4, docs/results.md): the two cases of
# cases/trajectories/ (R = 7 cm, smooth and rough 2 mm walls, 20 s), one thread each, side by
# side, resumable; then the reduced model's paper-scale prediction from each run's early (2-6 s)
# and late (after 3 turns) drift windows.
#   scripts/paper-trajectories.sh [CHUNK_SECONDS]    outputs in out/paper/
set -euo pipefail
cd "$(dirname "$0")/.."
chunk=${1:-100000}
mkdir -p out/paper
# Named under out/study/ so that benchmarks that pause the study (pkill -STOP -f out/study/tumbler)
# pause these runs too.
[[ -x out/study/tumbler-paper ]] || cp build/release/app/tumbler out/study/tumbler-paper
run() {
  local name=$1 out=out/paper/$1.h5
  [[ -f $out ]] && return 0
  local resume=(--force)
  [[ -f $out.ckpt ]] && resume=(--resume)
  out/study/tumbler-paper run "cases/trajectories/$name.toml" --out "$out" "${resume[@]}" \
    --stop-after "$chunk" --quiet >>"out/paper/$name.log" 2>&1 || (($? == 3))  # 3: stopped, resumable
}
run paper-smooth-f30 & run paper-rough2-f30 &
wait
for name in paper-smooth-f30 paper-rough2-f30; do
  f=out/paper/$name.h5
  [[ -f $f ]] || { echo "$name: not finished (resume: scripts/paper-trajectories.sh)"; continue; }
  fill=$(h5dump -a achieved_fill "$f" | sed -n 's/.*(0): *//p')
  echo "== $name (achieved fill $fill)"
  for window in early late; do
    echo "-- drift_$window"
    out/study/tumbler-paper predict --drift "$f" --drift-group "drift_$window" --radius 0.07 --fill "$fill" \
      --uncertainty 64 --plots "out/paper/${name}_predicted_$window" --force | tee "out/paper/${name}_prediction_$window.txt"
  done
done
