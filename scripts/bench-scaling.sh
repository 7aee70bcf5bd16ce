#!/usr/bin/env bash
# Cost against N (issue 5, docs/performance.md), one thread: `--scene loose`, loose beds
# (dem::fill_loose_bed, not settled) of growing R, short runs after a 5000-step warm-up. They
# are still falling and hold almost no contacts: this measures everything but the contacts.
# Prints N, particle-steps/s, ns per particle-step, contacts and neighbour pairs per particle,
# rebuilds. Hold the build lock:  flock /tmp/tumbler-build.lock bash scripts/bench-scaling.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tumbler="${TUMBLER:-$here/build/release/app/tumbler}"
steps="${STEPS:-1000}"
radii=(0.02 0.035 0.05 0.07 0.1)
row() {  # label=... row BENCH-OPTIONS
  "$tumbler" bench "$@" --steps "$steps" --repeat 3 --threads 1 --json 2>/dev/null |
    python3 -c '
import json, sys
r = json.load(sys.stdin); label = sys.argv[1]; n = r["particles"]
ps, ns, c, p, rb = r["particle_steps_per_second"], r["ns_per_particle_step_per_thread"], r["contacts"], r["neighbour_pairs"], r["rebuilds"]
print(f"{label:>8} {n:>8} {ps:>12.4g} {ns:>10.1f} {c/n:>10.2f} {p/n:>10.2f} {rb:>8}")' "$label"
}
printf "%8s %8s %12s %10s %10s %10s %8s\n" R N "psteps/s" "ns/pstep" "contacts/N" "pairs/N" rebuilds
for R in "${radii[@]}"; do label=$R row --scene loose --radius "$R"; done
