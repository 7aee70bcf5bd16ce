#!/usr/bin/env bash
# Cost against N (issue 5, docs/performance.md), one thread: `--scene loose`, beds of growing R
# (dem::fill_loose_bed, 30 % fill) settled first by dem::settle for SETTLE seconds (default
# 0.05 s, so that the bed has contacts; SETTLE=0: the falling loose bed, almost no contacts),
# then WARMUP steps of rotation and 3 repeats of STEPS steps. Prints N, particle-steps/s, ns per
# particle-step, contacts and neighbour pairs per particle, rebuilds per repeat.
# Hold the build lock:  flock /tmp/tumbler-build.lock bash scripts/bench-scaling.sh
# RADII="0.022 0.035" to choose the radii (default 0.022 ... 0.21 m, about 1e3 ... 1e6 particles).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tumbler="${TUMBLER:-$here/build/release/app/tumbler}"
steps="${STEPS:-1000}"
settle="${SETTLE:-0.05}"
warmup="${WARMUP:-1000}"
read -r -a radii <<< "${RADII:-0.022 0.035 0.05 0.07 0.1 0.14 0.21}"
row() {  # label=... row BENCH-OPTIONS
  "$tumbler" bench "$@" --settle "$settle" --warmup "$warmup" --steps "$steps" --repeat 3 --threads 1 --json 2>/dev/null |
    python3 -c '
import json, sys
r = json.load(sys.stdin); label = sys.argv[1]; n = r["particles"]
ps, ns, c, p, rb = r["particle_steps_per_second"], r["ns_per_particle_step_per_thread"], r["contacts"], r["neighbour_pairs"], r["rebuilds"]
print(f"{label:>8} {n:>8} {ps:>12.4g} {ns:>10.1f} {c/n:>10.2f} {p/n:>10.2f} {rb:>8}")' "$label"
}
printf "%8s %8s %12s %10s %10s %10s %8s\n" R N "psteps/s" "ns/pstep" "contacts/N" "pairs/N" rebuilds
for R in "${radii[@]}"; do label=$R row --scene loose --radius "$R"; done
