#!/usr/bin/env bash
# scripts/bed_from_snapshot.py: the bed holds the snapshot's particles to the last bit, `tumbler
# run --bed` takes it and starts from exactly those positions, and an existing file is replaced
# only with --force and only when it is a bed.
#   bed_from_snapshot_test.sh TUMBLER SCRIPT CASE RUN.h5
set -euo pipefail
tumbler=$1 script=$2 case_file=$3 run=$4
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$py" "$script" "$run" --out "$work/bed.txt" | grep -q "particles at t = " || fail "no summary line"
"$tumbler" run "$case_file" --bed "$work/bed.txt" --set run.duration_s=0.01 --no-pictures --quiet \
  --out "$work/from-bed.h5" > "$work/run.log" 2>&1 || { cat "$work/run.log"; fail "tumbler run refused the bed"; }

"$py" - "$run" "$work/bed.txt" "$work/from-bed.h5" <<'PY' || fail "bed and snapshot differ"
import sys, h5py, numpy as np
run, bed, new = sys.argv[1:]
with h5py.File(run, "r", locking=False) as f:
    g = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
    snap = np.column_stack([g[c][()] for c in ("species", "radius", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz")])
b = np.loadtxt(bed, comments="#")
assert b.shape == snap.shape, (b.shape, snap.shape)
assert np.array_equal(b, snap), "bed values differ from the snapshot's"
with h5py.File(new, "r", locking=False) as f:
    g = f["snapshots/000000"]
    start = np.column_stack([g[c][()] for c in ("radius", "x", "y", "z")])
key = lambda a: a[np.lexsort(a.T[::-1])]
assert np.array_equal(key(start), key(snap[:, 1:5])), "the run from the bed does not start at its positions"
print(f"bed of {len(b)} particles equals the snapshot; the run from it starts there")
PY

# Refusals: an existing file without --force; with --force, a file that is not a bed.
echo "keep me" > "$work/other.txt"
if "$py" "$script" "$run" --out "$work/bed.txt" 2> "$work/err"; then fail "replaced a bed without --force"; fi
grep -q "exists" "$work/err" || fail "no 'exists' in: $(cat "$work/err")"
if "$py" "$script" "$run" --out "$work/other.txt" --force 2> "$work/err"; then fail "replaced a file that is not a bed"; fi
grep -q "not a bed file" "$work/err" || fail "no 'not a bed file' in: $(cat "$work/err")"
[[ "$(cat "$work/other.txt")" == "keep me" ]] || fail "the foreign file was changed"
"$py" "$script" "$run" --out "$work/bed.txt" --force > /dev/null || fail "--force did not replace its own bed"
echo "PASS"
