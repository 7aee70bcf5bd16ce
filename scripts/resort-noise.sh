#!/usr/bin/env bash
# Re-sorting against seed-to-seed noise (issue 5, docs/performance.md): a re-sort changes the
# order of the force sums, so the trajectory diverges from the unsorted one like another seed's.
# This runs the speed-against-error scene (R = 2.5 cm, smooth, 30 %) with the study's contact
# (tc = 2e-4 s, tc/dt = 10) for 8 s of rotation, SEEDS seeds, with re-sorting off
# (resort_every = 0) and on (every 2000 steps, the default), so that the two ensembles'
# observables can be compared against their seed-to-seed spread. Finished runs are skipped.
#   scripts/resort-noise.sh [SEEDS]     then: python3 scripts/resort_noise_table.py
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-5}
out=out/resort-noise
mkdir -p "$out"
echo 10 >/proc/self/autogroup 2>/dev/null || true   # nice acts only inside the group (scripts/study.sh)
cp build/release/app/tumbler "$out/tumbler"
template=cases/speed-vs-error/r25-smooth.toml
for seed in $(seq 1 "$seeds"); do
  for every in 0 2000; do
    name="r25-resort${every}-s${seed}"
    [[ -f $out/$name.h5 ]] && continue
    sed -e "s/^name = .*/name = \"$name\"/" -e "s/^collision_time_s = .*/collision_time_s = 0.0002/" \
      -e "s/^dt_ratio = .*/dt_ratio = 10\nresort_every = $every/" -e "s/^seed = .*/seed = $seed/" \
      -e "s/^duration_s = .*/duration_s = 8/" "$template" > "$out/$name.toml"
    echo "== $(date -u +%FT%TZ) $name"
    nice -n 10 "$out/tumbler" run "$out/$name.toml" --out "$out/$name.h5" --force --quiet \
      > "$out/$name.log" 2>&1 || echo "   $name failed: see $out/$name.log"
  done
done
echo "resort-noise runs complete"
