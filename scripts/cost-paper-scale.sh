#!/usr/bin/env bash
# What one simulated second of a case costs on this machine (docs/scaling-out.md, "Cost"): our
# engine (`tumbler run`, the study's path: energy ledger and on-line analysis on) on 1 and 2
# threads, and LAMMPS on the deck `tumbler export-lammps` writes for the same case and bed
# (dumps every 5 ms, what `import-lammps` needs) on 1 and 2 MPI ranks, alternating, ROUNDS times
# each. Prints every measurement, the medians of free particle-steps per second, the core-hours
# per simulated second and the ratios of medians.
#
#   flock /tmp/tumbler-build.lock bash scripts/cost-paper-scale.sh CASE BED [--rounds 3] [--seconds 0.1] [--out-dir DIR]
#
# CASE is run for --seconds from BED (a bed file: `tumbler run --save-bed`, or
# scripts/bed_from_snapshot.py for a flowing state); our rate comes from the run's summary
# (rotation steps × free particles / wall time), LAMMPS's from its "Loop time" (setup excluded).
# Needs the release build and LAMMPS (bash scripts/setup.sh --peers).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tumbler="$here/build/release/app/tumbler"
rounds=3
seconds=0.1
out=""
args=()
while (($#)); do
  case "$1" in
    --rounds) rounds=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --out-dir) out=$2; shift 2 ;;
    --tumbler) tumbler=$2; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    -*) echo "cost-paper-scale: unknown option $1" >&2; exit 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
((${#args[@]} == 2)) || { echo "usage: cost-paper-scale.sh CASE BED [--rounds N] [--seconds S] [--out-dir DIR]" >&2; exit 2; }
case_file=$(realpath "${args[0]}")
bed=$(realpath "${args[1]}")
command -v lmp >/dev/null && command -v mpirun >/dev/null || bash "$here/scripts/setup.sh" --peers
[[ -x "$tumbler" ]] || { echo "cost-paper-scale: no $tumbler (build the release preset first)" >&2; exit 1; }
[[ -n "$out" ]] || out=$(mktemp -d "${TMPDIR:-/tmp}/cost-paper-scale.XXXXXX")
mkdir -p "$out"
out=$(realpath "$out")
[[ -z "$(ls -A "$out")" ]] || { echo "cost-paper-scale: --out-dir $out is not empty" >&2; exit 1; }

echo "# cost-paper-scale: $(date -u +%Y-%m-%dT%H:%M:%SZ), $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
echo "# case $case_file, bed $bed, $rounds rounds of $seconds s; folder $out"
"$tumbler" export-lammps "$case_file" --bed "$bed" --out-dir "$out/lammps" --quiet
dt=$(awk '/^timestep/ {print $2}' "$out/lammps/tumbler.in")
free=$(($(wc -l < "$bed") - 1))

results="$out/results.txt"
: > "$results"
ours() {  # threads round -> free particle-steps/s
  "$tumbler" run "$case_file" --bed "$bed" --threads "$1" --set run.duration_s="$seconds" --no-pictures \
    --quiet --out "$out/ours.t$1.r$2.h5" --json 2>"$out/ours.t$1.r$2.log" |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["particle_steps_per_second"])'
}
lammps() {  # ranks round -> free particle-steps/s from "Loop time of X on P procs for N steps with M atoms"
  local np=$1 log="$out/lammps/log.n$1.r$2"
  (cd "$out/lammps" && mpirun --allow-run-as-root --oversubscribe -np "$np" lmp -in tumbler.in \
     -var seconds "$seconds" -log "$log" -screen none) >/dev/null 2>&1 ||
    { echo "cost-paper-scale: LAMMPS failed, see $log" >&2; exit 1; }
  rm -f "$out/lammps/tumbler.dump"
  awk -v free="$free" '/^Loop time of/ {x=$4; n=$9} END {if (n) printf "%.6g\n", free*n/x}' "$log"
}

for ((k = 1; k <= rounds; ++k)); do
  for t in 1 2; do
    a=$(ours "$t" "$k")
    b=$(lammps "$t" "$k")
    printf "round %d, %d thread(s)/rank(s): tumbler %.4g  lammps %.4g free particle-steps/s\n" "$k" "$t" "$a" "$b"
    printf "%d tumbler %s\n%d lammps %s\n" "$t" "$a" "$t" "$b" >> "$results"
  done
done

echo
echo "# LAMMPS time split (round 1, 2 ranks):"
sed -n '/^Section |/,/^Total$/p' "$out/lammps/log.n2.r1" | grep -E "^(Pair|Neigh|Comm|Output|Modify|Other) " || true
echo
python3 - "$results" "$free" "$dt" <<'PY'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1])]
free, dt = int(sys.argv[2]), float(sys.argv[3])
med = {}
for cores in (1, 2):
    for code in ("tumbler", "lammps"):
        med[cores, code] = st.median(float(r[2]) for r in rows if int(r[0]) == cores and r[1] == code)
print(f"# medians: {free} free particles, dt = {dt:g} s ({1 / dt:.0f} steps per simulated second)")
print("| code | cores | free particle-steps/s | wall hours per simulated second | core-hours per simulated second |")
print("| --- | --- | --- | --- | --- |")
for code in ("tumbler", "lammps"):
    for cores in (1, 2):
        rate = med[cores, code]
        wall_h = free / dt / rate / 3600
        print(f"| {code} | {cores} | {rate:.3g} | {wall_h:.3g} | {cores * wall_h:.3g} |")
for cores in (1, 2):
    print(f"# ratio tumbler / lammps at {cores} core(s): {med[cores, 'tumbler'] / med[cores, 'lammps']:.2f}")
for code in ("tumbler", "lammps"):
    print(f"# {code}: 2 cores / 1 core speed-up {med[2, code] / med[1, code]:.2f}")
PY
