#!/usr/bin/env bash
# Cost against N without the host's noise (issue 5, docs/performance.md, "Cost against N"): for
# each settled bed, the instructions and the simulated cache misses per particle-step, counted by
# valgrind's cachegrind. Counts do not move with the load of a shared machine, as the times do.
# Cachegrind models two levels; here its "D1" is set to one core's L2 and its "LL" to the L3,
# read from /sys (or L2="SIZE,WAYS" and L3="SIZE,WAYS" in bytes), so a D1 miss is an L2 miss and
# an LL miss goes to DRAM. No prefetcher is modelled: a miss of a streamed array costs less than
# a gather's.
# One thread (cachegrind serialises threads). Each bed runs twice, LO and HI measured steps after
# the same warm-up; the difference of the two counts is HI − LO steps of stepping alone (the
# set-up, read and re-sort cancel).
#   BEDS=out/beds RADII="0.035 0.1" bash scripts/cost-counts.sh
# (docs/performance.md, "Cost against N", models a 1 MiB L2: L2=1048576,8)
# Beds: DIR/bed-R.txt as scripts/bench-scaling.sh saves them (the study's contact: TC=2e-4
# RATIO=10 SKIN=6e-4). STEPS="LO HI" (default "50 350"), the same for every radius of a call; for
# the largest beds call it alone with fewer (cachegrind runs at about 5·10^7 instructions a second
# here: 300 steps of 10^6 particles take about an hour).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tumbler="${TUMBLER:-$here/build/release/app/tumbler}"
beds="${BEDS:-$here/out/beds}"
read -r -a radii <<< "${RADII:-0.022 0.035 0.05 0.1 0.14 0.21}"
read -r lo hi <<< "${STEPS:-50 350}"
(( hi > lo )) || { echo "STEPS: HI ($hi) must exceed LO ($lo)" >&2; exit 1; }
command -v valgrind > /dev/null || { echo "valgrind is not installed (Debian package valgrind)" >&2; exit 1; }
cache() {  # cache LEVEL: "SIZE,WAYS" of cpu0's unified cache at that level, from /sys
  local d
  for d in /sys/devices/system/cpu/cpu0/cache/index*; do
    [[ $(cat "$d/level") == "$1" && $(cat "$d/type") == Unified ]] || continue
    local size
    size=$(cat "$d/size")
    echo "$(( ${size%K} * 1024 )),$(cat "$d/ways_of_associativity")"
    return
  done
  echo "no level-$1 cache in /sys: set L$1=SIZE,WAYS" >&2
  exit 1
}
l2_cache=${L2:-$(cache 2)}
l3_cache=${L3:-$(cache 3)}
[[ -n $l2_cache && -n $l3_cache ]] || exit 1
echo "cachegrind caches: L2 ${l2_cache%,*} B ${l2_cache#*,}-way (as its D1), L3 ${l3_cache%,*} B ${l3_cache#*,}-way (as its LL)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count() {  # count R STEPS: prints "Ir D1mr+D1mw DLmr+DLmw rebuilds particles contacts"
  valgrind --tool=cachegrind --cache-sim=yes --I1=32768,8,64 --D1="$l2_cache,64" --LL="$l3_cache,64" \
    --cachegrind-out-file="$work/cg.out" --log-file="$work/vg.log" \
    "$tumbler" bench --scene loose --radius "$1" --bed "$beds/bed-$1.txt" --collision-time 2e-4 --dt-ratio 10 \
    --skin 6e-4 --warmup 50 --steps "$2" --repeat 1 --threads 1 --resort 0 --analysis-every 0 --json \
    > "$work/bench.json" 2> "$work/bench.log" ||
    { echo "the bench under cachegrind failed (R = $1 m):" >&2; tail -n 5 "$work/bench.log" "$work/vg.log" >&2; return 1; }
  local summary
  summary=$(sed -n 's/^summary: //p' "$work/cg.out")
  python3 - "$work/bench.json" "$summary" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
Ir, I1mr, ILmr, Dr, D1mr, DLmr, Dw, D1mw, DLmw = map(int, sys.argv[2].split())
print(Ir, D1mr + D1mw, DLmr + DLmw, r["rebuilds"], r["particles"], r["contacts"])
EOF
}
printf "%6s %8s %10s %12s %12s %12s %10s %9s\n" R N contacts/N "instr/pstep" "L2miss/pstep" "L3miss/pstep" rebuilds steps
for R in "${radii[@]}"; do
  [[ -f $beds/bed-$R.txt ]] || { echo "no bed $beds/bed-$R.txt: settle it with scripts/bench-scaling.sh (BEDS=...)" >&2; exit 1; }
  first=$(count "$R" "$lo")
  second=$(count "$R" "$hi")
  read -r i1 m1 l1 rb1 n _ <<< "$first"
  read -r i2 m2 l2 rb2 _ c2 <<< "$second"
  python3 -c '
import sys
R, n, c, i1, i2, m1, m2, l1, l2, rb1, rb2, lo, hi = sys.argv[1:]
n, d = int(n), int(hi) - int(lo)
ps = n * d
print(f"{R:>6} {n:>8} {int(c) / n:>10.2f} {(int(i2) - int(i1)) / ps:>12.1f} {(int(m2) - int(m1)) / ps:>12.2f} "
      f"{(int(l2) - int(l1)) / ps:>12.3f} {int(rb2) - int(rb1):>10} {d:>9}")' \
    "$R" "$n" "$c2" "$i1" "$i2" "$m1" "$m2" "$l1" "$l2" "$rb1" "$rb2" "$lo" "$hi"
done
