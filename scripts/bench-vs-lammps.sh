#!/usr/bin/env bash
# Side by side with LAMMPS on the shared scaled tumbler (issue 5, docs/performance.md): our
# `tumbler bench --scene scaled-smooth` and LAMMPS's bench.in (pair granular + wall/gran/region)
# and bench_hh.in (gran/hooke/history), from the same settled bed, back to back and alternating,
# ROUNDS times each, on 1 thread / 1 rank and 2 threads / 2 MPI ranks. Prints every measurement,
# the medians and the ratios of medians (ours / LAMMPS), and the ratio within each round with
# its median: the two codes of one round run minutes apart, so the host's drift over the whole
# measurement cancels there. Ours also runs without the energy ledger (`--no-energy`), the work LAMMPS does:
# its decks keep no dissipation ledger.
#
# Hold the build lock for the whole measurement so that nothing else runs beside it:
#   flock /tmp/tumbler-build.lock bash scripts/bench-vs-lammps.sh [--rounds 5] [--steps 10000]
# Needs the release build (build/release/app/tumbler) and LAMMPS: bash scripts/setup.sh --peers.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
rounds=5
steps=10000
threads_list="1 2"
tumbler="$here/build/release/app/tumbler"
peers="$here/bench/data/lammps/tumbler"
while (($#)); do
  case "$1" in
    --rounds) rounds=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --threads) threads_list=$2; shift 2 ;;
    --tumbler) tumbler=$2; shift 2 ;;
    --peers) peers=$2; shift 2 ;;
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) echo "bench-vs-lammps: unknown option $1" >&2; exit 2 ;;
  esac
done

command -v lmp >/dev/null && command -v mpirun >/dev/null || bash "$here/scripts/setup.sh" --peers
command -v lmp >/dev/null || { echo "bench-vs-lammps: no 'lmp' after setup.sh --peers" >&2; exit 1; }
[[ -x "$tumbler" ]] || { echo "bench-vs-lammps: no $tumbler (build the release preset first)" >&2; exit 1; }
[[ -f "$peers/bench.in" && -f "$peers/settled_R0.035.restart" && -f "$peers/settled_R0.035.data" ]] ||
  { echo "bench-vs-lammps: the shared decks are not in $peers" >&2; exit 1; }

scratch=$(mktemp -d "${TMPDIR:-/tmp}/bench-vs-lammps.XXXXXX")
cp -r "$peers/." "$scratch/"
echo "# bench-vs-lammps: $(date -u +%Y-%m-%dT%H:%M:%SZ), $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
echo "# scratch folder $scratch; $rounds rounds of $steps steps; LAMMPS $(lmp -h | sed -n 's/^Large-scale.* - \(.*\)$/\1/p' | head -1)"
"$tumbler" bench --help >/dev/null

results="$scratch/results.txt"
: > "$results"
ours() {  # threads [--no-energy] -> particle-steps/s
  "$tumbler" bench --scene scaled-smooth --steps "$steps" --threads "$1" --repeat 1 ${2:-} \
    --bed-data "$scratch/settled_R0.035.data" --json 2>/dev/null |
    sed -n 's/.*"particle_steps_per_second": \([0-9.e+-]*\).*/\1/p'
}
lammps() {  # deck ranks tag -> particle-steps/s from "Loop time of X on P procs for N steps with M atoms"
  local deck=$1 np=$2 log="$scratch/log.$3"
  (cd "$scratch" && if ((np == 1)); then
       lmp -in "$deck" -var R 0.035 -var nmeas "$steps" -log "$log" -screen none
     else
       mpirun --allow-run-as-root -np "$np" lmp -in "$deck" -var R 0.035 -var nmeas "$steps" -log "$log" -screen none
     fi) >/dev/null 2>&1 || { echo "bench-vs-lammps: LAMMPS failed, see $log" >&2; exit 1; }
  awk '/^Loop time of/ {x=$4; n=$9; m=$12} END {if (n) printf "%.6g\n", m*n/x}' "$log"
}

for t in $threads_list; do
  for ((k = 1; k <= rounds; ++k)); do
    a=$(ours "$t")
    e=$(ours "$t" --no-energy)
    b=$(lammps bench.in "$t" "granular.t$t.$k")
    c=$(lammps bench_hh.in "$t" "hh.t$t.$k")
    printf "threads/ranks %d round %d: tumbler %.4g  tumbler-no-ledger %.4g  lammps-granular %.4g  lammps-hooke-history %.4g\n" "$t" "$k" "$a" "$e" "$b" "$c"
    printf "%d tumbler %s\n%d noledger %s\n%d granular %s\n%d hh %s\n" "$t" "$a" "$t" "$e" "$t" "$b" "$t" "$c" >> "$results"
  done
done

echo
echo "# LAMMPS time split (pair granular, first round, 1 rank):"
sed -n '/^Section |/,/^Total$/p' "$scratch/log.granular.t1.1" 2>/dev/null | grep -E "^(Pair|Neigh|Comm|Output|Modify|Other) " || true
echo
echo "# medians (particle-steps/s) and ratios of medians, tumbler / LAMMPS"
python3 - "$results" <<'PY'
import sys, statistics as st
from collections import defaultdict
v = defaultdict(list)
for line in open(sys.argv[1]):
    t, code, x = line.split()
    v[(int(t), code)].append(float(x))
ts = sorted({t for t, _ in v})
print(f"{'threads/ranks':>13} {'tumbler':>11} {'granular':>11} {'hooke/hist':>11} {'ours/gran':>9} {'ours/hh':>8} {'ns/ps/core':>10}")
med = {k: st.median(x) for k, x in v.items()}
for t in ts:
    b, c = med[(t, 'granular')], med[(t, 'hh')]
    for code, name in (('tumbler', 'tumbler'), ('noledger', 'no ledger')):
        a = med[(t, code)]
        print(f"{t:>13} {a:>11.4g} {b:>11.4g} {c:>11.4g} {a/b:>9.3f} {a/c:>8.3f} {1e9*t/a:>10.1f}  {name}")
print("# ratio within each round, ours / LAMMPS granular, and its median")
for t in ts:
    for code, name in (('tumbler', 'tumbler'), ('noledger', 'no ledger')):
        r = [a / b for a, b in zip(v[(t, code)], v[(t, 'granular')])]
        print(f"{t:>13} {' '.join(f'{x:.2f}' for x in r)}  median {st.median(r):.3f}  {name}")
if 1 in ts and 2 in ts:
    for code, name in (('tumbler', 'tumbler'), ('noledger', 'tumbler without the energy ledger'),
                       ('granular', 'LAMMPS granular'), ('hh', 'LAMMPS hooke/history')):
        print(f"parallel efficiency on 2 {name}: {med[(2, code)] / (2 * med[(1, code)]):.3f}")
PY
