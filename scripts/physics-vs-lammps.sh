#!/usr/bin/env bash
# Physics beside LAMMPS on the shared scaled tumbler (issue 5, docs/performance.md "Physics beside
# LAMMPS"): LAMMPS's bench.in plus a dump every --every seconds (scripts/lammps/physics.in), then
# `tumbler compare-lammps`, which runs our scaled-smooth scene from the same settled bed for the
# same simulated time and puts both through the same analysis (dem/analysis/observables.hpp):
# kinetic energy (translational, rotational), angle of repose, centroid angle, surface velocity,
# flowing-layer thickness; the time series and time means ± SE (block averages).
#
# Hold the build lock for the whole comparison (one run at a time on the shared cores):
#   flock /tmp/tumbler-build.lock bash scripts/physics-vs-lammps.sh [--duration 1] [--every 0.01]
#       [--print-every 0.05] [--window-start 0.2] [--blocks 5] [--ranks 2] [--threads 1]
#       [--scratch DIR] [--skip-lammps]   (DIR: default in the scratch= line below)
# --skip-lammps reuses the scratch folder's physics.dump; our run is always redone unless
# --reuse-ours (then scratch/ours.dump is read back). LAMMPS output stays in the scratch folder
# (two dumps of ~0.65 MB per frame); nothing is written into the repository.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
duration=1 every=0.01 print_every=0.05 window_start=0.2 blocks=5 ranks=2 threads=1
scratch=/tmp/lmp-phys skip_lammps=0 reuse_ours=0
tumbler="$here/build/release/app/tumbler"
peers="$here/bench/data/lammps/tumbler"
while (($#)); do
  case "$1" in
    --duration) duration=$2; shift 2 ;;
    --every) every=$2; shift 2 ;;
    --print-every) print_every=$2; shift 2 ;;
    --window-start) window_start=$2; shift 2 ;;
    --blocks) blocks=$2; shift 2 ;;
    --ranks) ranks=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --scratch) scratch=$2; shift 2 ;;
    --skip-lammps) skip_lammps=1; shift ;;
    --reuse-ours) reuse_ours=1; shift ;;
    --tumbler) tumbler=$2; shift 2 ;;
    --peers) peers=$2; shift 2 ;;
    -h|--help) sed -n 2,17p "$0"; exit 0 ;;
    *) echo "physics-vs-lammps: unknown option $1" >&2; exit 2 ;;
  esac
done

[[ "$ranks" =~ ^[1-9][0-9]*$ ]] || { echo "physics-vs-lammps: --ranks $ranks: must be a whole number >= 1" >&2; exit 2; }
command -v lmp >/dev/null && command -v mpirun >/dev/null || bash "$here/scripts/setup.sh" --peers
command -v lmp >/dev/null || { echo "physics-vs-lammps: no 'lmp' after setup.sh --peers" >&2; exit 1; }
[[ -x "$tumbler" ]] || { echo "physics-vs-lammps: no $tumbler (build the release preset first)" >&2; exit 1; }
[[ -f "$peers/bench.in" && -f "$peers/settled_R0.035.restart" && -f "$peers/settled_R0.035.data" ]] ||
  { echo "physics-vs-lammps: the shared decks are not in $peers" >&2; exit 1; }

# Steps from seconds at Δt = 2 µs (the shared scene's); both must be whole numbers of steps.
steps_of() {  # name seconds
  python3 -c "import sys; n = float(sys.argv[2]) / 2e-6; r = round(n)
if r < 1 or abs(n - r) > 1e-6 * max(1, r): sys.exit('physics-vs-lammps: %s = %s s: must be a positive whole number of 2 us steps' % (sys.argv[1], sys.argv[2]))
print(r)" "$1" "$2"
}
nsteps=$(steps_of --duration "$duration")
dumpevery=$(steps_of --every "$every")

mkdir -p "$scratch"
echo "# physics-vs-lammps: $(date -u +%Y-%m-%dT%H:%M:%SZ), $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores," \
     "revision $(git -C "$here" describe --always --dirty --abbrev=12)"
echo "# scratch $scratch; $duration s = $nsteps steps, samples every $every s = $dumpevery steps;" \
     "LAMMPS $(lmp -h | sed -n 's/^Large-scale Atomic.Molecular Massively Parallel Simulator - //p' | head -1) on $ranks rank(s), ours on $threads thread(s)"

if ((!skip_lammps)); then
  cp -r "$peers/." "$scratch/"
  chmod -R u+w "$scratch"
  cp "$here/scripts/lammps/physics.in" "$scratch/"
  rm -f "$scratch/physics.dump"
  t0=$(date +%s)
  (cd "$scratch" && if ((ranks == 1)); then
       lmp -in physics.in -var R 0.035 -var nsteps "$nsteps" -var dumpevery "$dumpevery" -log log.physics -screen none
     else
       mpirun --allow-run-as-root -np "$ranks" lmp -in physics.in -var R 0.035 -var nsteps "$nsteps" \
         -var dumpevery "$dumpevery" -log log.physics -screen none
     fi) >/dev/null 2>&1 || { echo "physics-vs-lammps: LAMMPS failed, see $scratch/log.physics" >&2; exit 1; }
  echo "# LAMMPS: $(( $(date +%s) - t0 )) s wall"
  grep '^Loop time' "$scratch/log.physics" | tail -1 | sed 's/^/# LAMMPS: /'
fi
[[ -s "$scratch/physics.dump" ]] || { echo "physics-vs-lammps: no $scratch/physics.dump" >&2; exit 1; }

common=(--lammps-dump "$scratch/physics.dump" --bed-data "$scratch/settled_R0.035.data" --duration "$duration"
        --every "$every" --print-every "$print_every" --window-start "$window_start" --blocks "$blocks")
if ((!reuse_ours)); then
  t0=$(date +%s)
  "$tumbler" compare-lammps "${common[@]}" --threads "$threads" --write-dump "$scratch/ours.dump" > "$scratch/compare.txt"
  echo "# ours: $(( $(date +%s) - t0 )) s wall (run and analysis)"
fi
# The same comparison again from our dump (no re-run): the table and its JSON.
"$tumbler" compare-lammps "${common[@]}" --ours-dump "$scratch/ours.dump" > "$scratch/compare-readback.txt" 2>/dev/null
"$tumbler" compare-lammps "${common[@]}" --ours-dump "$scratch/ours.dump" --json > "$scratch/compare.json" 2>/dev/null
if ((!reuse_ours)); then
  # Our series read back through the dump path must give the table of the live run exactly.
  if ! diff <(sed 1,2d "$scratch/compare.txt") <(sed 1,2d "$scratch/compare-readback.txt") >/dev/null; then
    echo "physics-vs-lammps: the table from ours.dump differs from the live run's (see $scratch/compare*.txt)" >&2
    exit 1
  fi
fi
cat "$scratch/compare-readback.txt"
echo "# JSON: $scratch/compare.json"
