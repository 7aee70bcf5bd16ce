#!/usr/bin/env bash
# A change of the arithmetic against seed-to-seed noise (issue 5, docs/performance.md): a change
# that reorders the force sums (a re-sort) or rounds them otherwise (FMA contraction) makes the
# trajectory diverge from the unchanged one like another seed's. This runs the speed-against-error
# scene (R = 2.5 cm, smooth, 30 %) with the study's contact (tc = 2e-4 s, tc/dt = 10) for 8 s of
# rotation, SEEDS seeds, in two variants, so that the two ensembles' observables can be compared
# against their seed-to-seed spread. Finished runs are skipped.
#   scripts/resort-noise.sh [SEEDS]           re-sorting off (resort_every = 0) and on (2000)
#   PAIR=fma scripts/resort-noise.sh [SEEDS]  the default build against build/fma (TUMBLER_FMA=ON)
# then: python3 scripts/resort_noise_table.py [--pair fma]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-5}
out=out/resort-noise
mkdir -p "$out"
echo 10 >/proc/self/autogroup 2>/dev/null || true   # nice acts only inside the group (docs/sweeps.md)
cp build/release/app/tumbler "$out/tumbler"
pair=${PAIR:-resort}
case $pair in
  resort) variants=(resort0 resort2000) ;;
  fma)
    [[ -x build/fma/app/tumbler ]] ||
      { echo "no build/fma: cmake -S . -B build/fma -G Ninja -DCMAKE_BUILD_TYPE=Release -DTUMBLER_FMA=ON" >&2; exit 1; }
    cp build/fma/app/tumbler "$out/tumbler-fma"
    variants=(fma0 fma1) ;;
  *) echo "PAIR=$pair: allowed resort, fma" >&2; exit 1 ;;
esac
template=cases/speed-vs-error/r25-smooth.toml
for seed in $(seq 1 "$seeds"); do
  for v in "${variants[@]}"; do
    every=2000 bin=$out/tumbler
    [[ $v == resort0 ]] && every=0
    [[ $v == fma1 ]] && bin=$out/tumbler-fma
    name="r25-$v-s${seed}"
    [[ -f $out/$name.h5 ]] && continue
    sed -e "s/^name = .*/name = \"$name\"/" -e "s/^collision_time_s = .*/collision_time_s = 0.0002/" \
      -e "s/^dt_ratio = .*/dt_ratio = 10\nresort_every = $every/" -e "s/^seed = .*/seed = $seed/" \
      -e "s/^duration_s = .*/duration_s = 8/" "$template" > "$out/$name.toml"
    echo "== $(date -u +%FT%TZ) $name"
    nice -n 10 "$bin" run "$out/$name.toml" --out "$out/$name.h5" --force --quiet \
      > "$out/$name.log" 2>&1 || echo "   $name failed: see $out/$name.log"
  done
done
echo "$pair noise runs complete"
