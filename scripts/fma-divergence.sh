#!/usr/bin/env bash
# How fast the FMA build's trajectory leaves the default build's (issue 5, docs/performance.md):
# both start from one settled bed (settled and saved by the default build) of the speed-against-
# error scene (R = 2.5 cm, smooth, 30 %) with the study's contact (tc = 2e-4 s, tc/dt = 10), and
# run 10^4 steps (0.2 s) of rotation with a snapshot every 1000; a bed of another seed runs beside
# them for the seed-to-seed scale, and the default build runs twice (it must agree with itself). Needs build/fma (cmake -S . -B build/fma -DTUMBLER_FMA=ON).
#   scripts/fma-divergence.sh     then it prints scripts/trajectory_divergence.py's table
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/fma-divergence
rm -rf "$out"
mkdir -p "$out"
[[ -x build/fma/app/tumbler ]] || { echo "no build/fma/app/tumbler" >&2; exit 1; }
sed -e "s/^collision_time_s = .*/collision_time_s = 0.0002/" -e "s/^dt_ratio = .*/dt_ratio = 10/" \
  -e "s/^duration_s = .*/duration_s = 0.2/" -e "s/^snapshot_interval_s = .*/snapshot_interval_s = 0.02/" \
  -e "s/^pictures = .*/pictures = false/" cases/speed-vs-error/r25-smooth.toml > "$out/case.toml"
sed -e "s/^seed = .*/seed = 2/" "$out/case.toml" > "$out/case-seed2.toml"
build/release/app/tumbler run "$out/case.toml" --out "$out/saver.h5" --save-bed "$out/bed.txt" --quiet > /dev/null
for run in default default-again; do
  build/release/app/tumbler run "$out/case.toml" --out "$out/$run.h5" --bed "$out/bed.txt" --quiet > /dev/null
done
build/fma/app/tumbler run "$out/case.toml" --out "$out/fma.h5" --bed "$out/bed.txt" --quiet > /dev/null
build/release/app/tumbler run "$out/case-seed2.toml" --out "$out/seed2.h5" --quiet > /dev/null
/usr/bin/python3 scripts/trajectory_divergence.py "$out/default.h5" "$out/default-again.h5" "$out/fma.h5" "$out/seed2.h5" 1308
