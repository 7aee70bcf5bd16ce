#!/usr/bin/env bash
# Cost against N (issue 5, docs/performance.md), THREADS threads (default 1): `--scene loose`, beds of growing R
# (dem::fill_loose_bed, 30 % fill) settled first by dem::settle for SETTLE seconds (default
# 0.05 s, so that the bed has contacts; SETTLE=0: the falling loose bed, almost no contacts),
# then WARMUP steps of rotation and 3 repeats of STEPS steps. Prints N, particle-steps/s, ns per
# particle-step, contacts and neighbour pairs per particle, rebuilds per repeat.
# Hold the build lock:  flock /tmp/tumbler-build.lock bash scripts/bench-scaling.sh
# RADII="0.022 0.035" to choose the radii (default 0.022 ... 0.21 m, about 1e3 ... 1e6 particles).
# TC, RATIO and SKIN (m) set the contact and the skin (default: the shared scene's, 1e-4 s, 50 and
# 0.2 mm); e.g. the study's contact, TC=2e-4 RATIO=10 SKIN=6e-4, settles 10x faster.
# BEDS=DIR keeps the settled beds: a radius whose DIR/bed-R.txt exists starts from it (no
# settle), otherwise its bed is saved there after the settle. So the long settles (an hour at
# 1e6 particles) can run beside other work, and the measurement later on a quiet machine:
#   BEDS=out/beds SETTLE=0.4 ... bench-scaling.sh   (settle and save; the rates are not kept)
#   BEDS=out/beds ... flock /tmp/tumbler-build.lock bench-scaling.sh   (measure, study paused)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tumbler="${TUMBLER:-$here/build/release/app/tumbler}"
steps="${STEPS:-1000}"
settle="${SETTLE:-0.05}"
warmup="${WARMUP:-1000}"
contact=(--collision-time "${TC:-0}" --dt-ratio "${RATIO:-0}" --skin "${SKIN:-0}")
read -r -a radii <<< "${RADII:-0.022 0.035 0.05 0.07 0.1 0.14 0.21}"
row() {  # label=... row BENCH-OPTIONS
  "$tumbler" bench "$@" --settle "$settle" --warmup "$warmup" --steps "$steps" --repeat 3 --threads "${THREADS:-1}" "${contact[@]}" --json 2>/dev/null |
    python3 -c '
import json, sys
r = json.load(sys.stdin); label = sys.argv[1]; n = r["particles"]
ps, ns, c, p, rb = r["particle_steps_per_second"], r["ns_per_particle_step_per_thread"], r["contacts"], r["neighbour_pairs"], r["rebuilds"]
print(f"{label:>8} {n:>8} {ps:>12.4g} {ns:>10.1f} {c/n:>10.2f} {p/n:>10.2f} {rb:>8}")' "$label"
}
printf "%8s %8s %12s %10s %10s %10s %8s\n" R N "psteps/s" "ns/pstep" "contacts/N" "pairs/N" rebuilds
[[ -n ${BEDS:-} ]] && mkdir -p "$BEDS"
for R in "${radii[@]}"; do
  bed=()
  if [[ -n ${BEDS:-} ]]; then
    if [[ -f $BEDS/bed-$R.txt ]]; then bed=(--bed "$BEDS/bed-$R.txt"); else bed=(--save-bed "$BEDS/bed-$R.txt"); fi
  fi
  label=$R row --scene loose --radius "$R" "${bed[@]}"
done
