#!/usr/bin/env bash
# `tumbler sweep` on this machine: a sweep file of the CI case (two fills, two seeds) expands into
# validated cases and a manifest; `sweep run --jobs 2` with 1-s chunks advances every point over
# several chunks to the end; each point's run equals, bit for bit, the same case run in one go;
# status and collect see every point; a point that fails (so slow a rotation that its trajectory
# buffers exceed the memory: refused when the run starts, not when it is expanded) is
# marked failed and skipped while the others finish; and bad sweep files are refused naming the
# key. Usage: sweep_local.sh TUMBLER CASE WORKDIR
set -euo pipefail
tumbler=$1 case=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
sed -e 's/^duration_s = .*/duration_s = 2/' -e 's/^settle_s = .*/settle_s = 0.2/' -e 's/^pictures = .*/pictures = false/' \
  "$case" > "$work/base.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
base = "base.toml"
name = "ci-{fill}-s{seed}"
seeds = [1, 2]
until_settled = false
[axes.fill]
labels = ["f30", "f35", "bad"]
values = [{ "tumbler.fill" = 0.3 }, { "tumbler.fill" = 0.35 }, { "tumbler.fill" = 0.3, "tumbler.rpm" = 1e-7 }]
TOML
"$tumbler" sweep expand "$work/sweep.toml" --out-dir "$work/s" > /dev/null
[[ $(wc -l < "$work/s/manifest.csv") == 7 ]] || { echo "FAIL: the manifest does not list 6 points:"; cat "$work/s/manifest.csv"; exit 1; }
grep -q "^fill = 0.35" "$work/s/cases/ci-f35-s2.toml" && grep -q "^seed = 2" "$work/s/cases/ci-f35-s2.toml" &&
  grep -q '^name = "ci-f35-s2"' "$work/s/cases/ci-f35-s2.toml" || { echo "FAIL: the point's case does not hold its keys"; exit 1; }
status=0
"$tumbler" sweep run "$work/s" --jobs 2 --chunk-s 1 > "$work/run.log" || status=$?
((status == 2)) || { echo "FAIL: sweep run with a failing point exited $status, not 2"; cat "$work/run.log"; exit 1; }
grep -q "6 points: 0 pending, 0 resumable, 4 finished, 2 failed" "$work/run.log" || { echo "FAIL:"; cat "$work/run.log"; exit 1; }
grep -q "rpm" "$work/s/ci-bad-s1.failed" || { echo "FAIL: the failure does not name the key"; cat "$work/s/ci-bad-s1.failed"; exit 1; }
chunks=$(grep -c "ci-f30-s1 (" "$work/run.log")
((chunks >= 2)) || { echo "FAIL: ci-f30-s1 ran in $chunks chunk(s); 1-s chunks should take several"; exit 1; }
for name in ci-f30-s1 ci-f35-s2; do
  "$tumbler" run "$work/s/cases/$name.toml" --out "$work/one-go/$name.h5" --quiet > /dev/null
  /usr/bin/python3 - "$work/one-go/$name.h5" "$work/s/$name.h5" <<'PY'
import sys
import h5py
import numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
for group in ("series", "drift", "drift_early"):
    for name in a[group]:
        if not np.array_equal(a[group][name][()], b[group][name][()], equal_nan=True):
            sys.exit(f"FAIL: {sys.argv[2]}: /{group}/{name} differs from the run in one go")
print(f"{sys.argv[2]}: equal to the run in one go")
PY
done
"$tumbler" sweep collect "$work/s" > /dev/null
grep -q "^f30,0.3,2,2,0," "$work/s/collected.csv" && grep -q "^bad,0.3,2,0,0," "$work/s/collected.csv" ||
  { echo "FAIL: collect:"; cat "$work/s/collected.csv"; exit 1; }
"$tumbler" sweep slurm "$work/s" --time 10:00 --margin-s 60 > /dev/null
grep -q "#SBATCH --array=0-5" "$work/s/slurm.sh" && grep -q "sweep task .* --stop-after 540 " "$work/s/slurm.sh" ||
  { echo "FAIL: the Slurm script:"; cat "$work/s/slurm.sh"; exit 1; }
# Refusals: each names what is wrong.
refused() {  # refused PATTERN SWEEP_TEXT
  printf '%s\n' "$2" > "$work/bad.toml"
  if "$tumbler" sweep expand "$work/bad.toml" --out-dir "$work/bad" > "$work/bad.log" 2>&1; then echo "FAIL: accepted: $2"; exit 1; fi
  grep -q -- "$1" "$work/bad.log" || { echo "FAIL: expected '$1' for: $2"; cat "$work/bad.log"; exit 1; }
}
refused "sweep.bse is not a sweep key" $'[sweep]\nbase = "base.toml"\nbse = 1'
refused "one per point of the axis" $'[sweep]\nbase = "base.toml"\n[axes.a]\n"tumbler.fill" = [0.3, 0.4]\n"tumbler.rpm" = [10]'
refused "two points are named" $'[sweep]\nbase = "base.toml"\nname = "x"\n[axes.a]\n"tumbler.fill" = [0.3, 0.4]'
refused "tumbler.fill = 1.5" $'[sweep]\nbase = "base.toml"\nname = "x-{a}"\n[axes.a]\n"tumbler.fill" = [0.3, 1.5]'
refused "names its section" $'[sweep]\nbase = "base.toml"\nname = "x-{a}"\n[axes.a]\nfill = [0.3]'
cp "$work/bad.toml" "$work/other.toml" && sed -i 's/^fill = \[0.3\]/"tumbler.rpm" = [10]/' "$work/other.toml"
if "$tumbler" sweep expand "$work/other.toml" --out-dir "$work/s" > "$work/other.log" 2>&1; then echo "FAIL: expanded another sweep into a sweep's folder"; exit 1; fi
grep -q "holds another sweep" "$work/other.log" || { cat "$work/other.log"; exit 1; }
echo "sweep: expanded, run in chunks, equal to one-go runs, failures kept apart, collected"
