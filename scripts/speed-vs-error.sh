#!/usr/bin/env bash
# Speed against error at the scene level (issue 5, docs/performance.md): the scaled smooth scene
# at R = 2.5 cm (30 % fill, 15 rpm) with collision time tc in {1e-4, 2e-4, 5e-4} s and tc/dt in
# {10, 20, 50}, SEEDS seeds each, 4 s of rotation after the settle. The paper's settings
# (tc = 1e-4 s, tc/dt = 50) are the reference. Each run's summary goes to out/speed-vs-error/;
# finished runs are skipped, so the script can be stopped and started again.
#   scripts/speed-vs-error.sh [SEEDS]     then: /usr/bin/python3 scripts/speed_vs_error_table.py
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-3}
out=out/speed-vs-error
mkdir -p "$out"
echo 10 >/proc/self/autogroup 2>/dev/null || true   # nice acts only inside the group (docs/sweeps.md)
cp build/release/app/tumbler "$out/tumbler"
template=cases/speed-vs-error/r25-smooth.toml
for seed in $(seq 1 "$seeds"); do
  for tc in 0.0005 0.0002 0.0001; do
    for ratio in 10 20 50; do
      name="r25-tc${tc}-n${ratio}-s${seed}"
      [[ -f $out/$name.h5 ]] && continue
      sed -e "s/^name = .*/name = \"$name\"/" -e "s/^collision_time_s = .*/collision_time_s = $tc/" \
        -e "s/^dt_ratio = .*/dt_ratio = $ratio/" -e "s/^seed = .*/seed = $seed/" "$template" > "$out/$name.toml"
      echo "== $(date -u +%FT%TZ) $name"
      nice -n 10 "$out/tumbler" run "$out/$name.toml" --out "$out/$name.h5" --force --quiet \
        > "$out/$name.log" 2>&1 || echo "   $name failed: see $out/$name.log"
    done
  done
done
echo "speed-vs-error runs complete"
