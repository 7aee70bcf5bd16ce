#!/usr/bin/env bash
# `tumbler sweep slurm` against the real single-node Slurm of tests/slurm/cluster.sh: a 4-point
# sweep of the CI case (two fills, two seeds), each point needing more than one allocation of a
# 1-minute limit, submitted as the job array `sweep slurm` writes. Checks that the array drains,
# that at least one task requeued itself (its log says so), that `sweep status` and
# `sweep collect` see every point finished, and that each point's run file equals, bit for bit,
# a run of the same case on this machine without Slurm. About 4-6 minutes on an idle machine.
# Usage: sweep_on_slurm.sh TUMBLER CASE   (SWEEP_DURATION_S, default 12: the rotation per point)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tumbler=$(realpath "$1") case=$(realpath "$2")
duration=${SWEEP_DURATION_S:-12}
export SLURM_CONF
SLURM_CONF=$("$here/cluster.sh" env | sed 's/^export SLURM_CONF=//')
started=0
"$here/cluster.sh" status > /dev/null 2>&1 || { "$here/cluster.sh" start; started=1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/sweep-slurm.XXXXXX")
job=
cleanup() {
  [[ -n $job ]] && scancel "$job" 2> /dev/null || true
  ((started)) && "$here/cluster.sh" stop
  rm -rf "$work"
}
trap cleanup EXIT
sed -e "s/^duration_s = .*/duration_s = $duration/" -e 's/^settle_s = .*/settle_s = 0.2/' "$case" > "$work/base.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
base = "base.toml"
name = "slurm-{fill}-s{seed}"
seeds = [1, 2]
until_settled = false
[axes.fill]
labels = ["f30", "f35"]
"tumbler.fill" = [0.3, 0.35]
TOML
"$tumbler" sweep expand "$work/sweep.toml" --out-dir "$work/sweep"
# 60 s limit, the run stops 45 s before it: 15 s of wall time an allocation.
"$tumbler" sweep slurm "$work/sweep" --time 1 --margin-s 45
job=$(sbatch --parsable "$work/sweep/slurm.sh")
echo "submitted array $job"
for ((waited = 0; waited < 900; waited += 5)); do
  [[ -z $(squeue -h -j "$job" 2> /dev/null) ]] && break
  sleep 5
done
[[ -z $(squeue -h -j "$job" 2> /dev/null) ]] || { echo "FAIL: the array did not drain in 900 s:"; squeue; exit 1; }
job_done=$job job=
cat "$work/sweep"/slurm-*.out
grep -q "requeued" "$work/sweep"/slurm-*.out || { echo "FAIL: no task requeued itself (each point should need > 1 allocation)"; exit 1; }
status=$("$tumbler" sweep status "$work/sweep")
echo "$status"
grep -q "4 points: 0 pending, 0 resumable, 4 finished, 0 failed" <<<"$status" || { echo "FAIL: not every point finished"; exit 1; }
"$tumbler" sweep collect "$work/sweep" > /dev/null
[[ $(grep -c ',2,2,' "$work/sweep/collected.csv") == 2 ]] || { echo "FAIL: collect does not see both seeds of both fills:"; cat "$work/sweep/collected.csv"; exit 1; }
# The same cases without Slurm, in one go each: the same bits.
for point in "$work"/sweep/cases/*.toml; do
  name=$(basename "$point" .toml)
  "$tumbler" run "$point" --out "$work/local/$name.h5" --quiet --no-pictures > /dev/null
  /usr/bin/python3 - "$work/local/$name.h5" "$work/sweep/$name.h5" <<'PY'
import sys
import h5py
import numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
for group in ("series", "drift", "drift_early", "drift_late", "drift_state"):
    for name in a[group]:
        if not np.array_equal(a[group][name][()], b[group][name][()], equal_nan=True):
            sys.exit(f"FAIL: {sys.argv[2]}: /{group}/{name} differs from the run without Slurm")
last = lambda f: f["snapshots"][sorted(f["snapshots"])[-1]]
for name in ("x", "y", "z", "vx", "vy", "vz"):
    if not np.array_equal(last(a)[name][()], last(b)[name][()]):
        sys.exit(f"FAIL: {sys.argv[2]}: the final snapshot's {name} differs")
print(f"{sys.argv[2]}: equal to the run without Slurm")
PY
done
echo "sweep on Slurm (array $job_done): 4 points finished over requeues, each equal to a local run"
