#!/usr/bin/env bash
# The exported deck in the real LAMMPS (ctest label `peers`; skipped, exit 77, without `lmp`):
#   ci-smooth exported (bed filled and settled by our engine), its coefficients by LAMMPS's
#   equation within the tolerance and as printed; 400 steps on 1 and on 2 MPI ranks (every
#   particle kept, the wall's angle omega t, the same frames); two-particle and wall collisions
#   in LAMMPS against the equation and ours; a particle on the smooth wall moves with omega x r;
#   a rough-wall export's particles turn rigidly at omega; 3 s on 2 ranks imported
#   (import-lammps), every dataset described, `predict --drift` and `combine` with our run of seed 2.
# usage: lammps_deck_test.sh TUMBLER SOURCE_DIR WORK_DIR
set -euo pipefail
tumbler=$1 src=$2 work=$3
if ! command -v lmp >/dev/null; then
  echo "SKIPPED: LAMMPS (lmp) is not installed; bash scripts/setup.sh --peers installs it (Debian lammps, openmpi-bin)"
  exit 77
fi
if ! command -v mpirun >/dev/null; then
  echo "SKIPPED: mpirun is not installed; bash scripts/setup.sh --peers installs it (openmpi-bin)"
  exit 77
fi
check="python3 $src/tests/peers/check_deck.py"
lmp1=(nice -n 5 lmp)
lmp2=(nice -n 5 mpirun --allow-run-as-root --oversubscribe -np 2 lmp)
rm -rf "$work"
mkdir -p "$work"
cd "$work"

echo "== export ci-smooth"
"$tumbler" export-lammps "$src/cases/ci-smooth.toml" --out-dir smooth --quiet --json > export.json
atoms=$(python3 -c "import json; p = json.load(open('export.json'))['particles']; print(p['small'] + p['large'] + p['wall'])")
omega=$(python3 -c "import json; print(repr(json.load(open('export.json'))['omega_rad_s']))")
python3 "$src/tests/app/check_json.py" export.json
$check coefficients smooth export.json

echo "== 400 steps on 1 and on 2 ranks"
(cd smooth && "${lmp1[@]}" -in tumbler.in -var steps 400 -var dump_file r1.dump -log log.r1 -screen none)
(cd smooth && "${lmp2[@]}" -in tumbler.in -var steps 400 -var dump_file r2.dump -log log.r2 -screen none)
$check run-log smooth/log.r1 "$atoms" "$omega"
$check run-log smooth/log.r2 "$atoms" "$omega"
$check same-frames smooth/r1.dump smooth/r2.dump

echo "== collisions and the smooth wall's surface velocity"
$check collisions smooth "${lmp1[@]}"
$check wall-probe smooth "${lmp1[@]}"

echo "== a rough wall"
sed -e 's/^wall = "smooth"/wall = "rough"\nwall_particle_d_mm = 2/' -e 's/^name = "ci-smooth"/name = "ci-rough"/' \
  "$src/cases/ci-smooth.toml" > ci-rough.toml
"$tumbler" export-lammps ci-rough.toml --bed smooth/bed.txt --out-dir rough --json > export-rough.json
ratoms=$(python3 -c "import json; p = json.load(open('export-rough.json'))['particles']; print(p['small'] + p['large'] + p['wall'])")
(cd rough && "${lmp2[@]}" -in tumbler.in -var steps 400 -var wall_dump_every 100 -log log.r2 -screen none)
$check run-log rough/log.r2 "$ratoms" "$omega"
$check rough-wall rough rough/wall.dump
$check collisions rough "${lmp1[@]}"

echo "== 3 s on 2 ranks, imported"
(cd smooth && "${lmp2[@]}" -in tumbler.in -var seconds 3 -log log.run -screen none)
"$tumbler" import-lammps smooth/tumbler.dump --case "$src/cases/ci-smooth.toml" --out lammps.h5 --json > import.json
python3 "$src/tests/app/check_json.py" import.json
python3 - <<'PY'
import json
j = json.load(open("import.json"))
print("import: %d frames, %g s, %d passes, I(t_end) = %+.3f" % (j["frames"]["read"], j["simulated_s"], j["passes"]["all"],
                                                               j["index_so_far"][-1]["I"]))
assert j["frames"]["read"] == 601 and j["frames"]["analysed"] == 601, j["frames"]
assert abs(j["simulated_s"] - 3) < 1e-9 and j["passes"]["all"] > 0
PY
if /usr/bin/python3 -c "import h5py" 2>/dev/null; then
  /usr/bin/python3 "$src/tests/python/every_dataset_described.py" --run lammps.h5
fi
"$tumbler" predict --drift lammps.h5 > predict.txt
grep -q "R from run file" predict.txt
"$tumbler" run "$src/cases/ci-smooth.toml" --set run.seed=2 --set run.duration_s=3 --out ours-s2.h5 --quiet --no-pictures > /dev/null
"$tumbler" combine lammps.h5 ours-s2.h5
echo "lammps_deck_test: all checks passed"
