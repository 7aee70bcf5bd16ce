#!/usr/bin/env bash
# `tumbler run --extend`: a finished run of 0.6 s extended by 0.4 s from its final restart equals,
# bit for bit, the same case run for 1 s in one go: every series, every drift table and
# trajectory column, the final snapshot (positions, velocities, spins) and the results. Also: the
# extension records itself, the restart it continues from is kept for the next extension, and
# --extend refuses a run that has not finished and one without a restart.
# Usage: extend_matches_longer_run.sh TUMBLER CASE WORKDIR
set -euo pipefail
tumbler=$1 case=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
sed -e 's/^duration_s = .*/duration_s = 1.0/' -e 's/^settle_s = .*/settle_s = 0.1/' -e 's/^pictures = .*/pictures = false/' \
  "$case" > "$work/long.toml"
sed -e 's/^duration_s = .*/duration_s = 0.6/' "$work/long.toml" > "$work/short.toml"
"$tumbler" run "$work/long.toml" --out "$work/long.h5" --quiet > "$work/long.log"
"$tumbler" run "$work/short.toml" --out "$work/ext.h5" --quiet > "$work/short.log"
[[ -f $work/ext.h5.restart ]] || { echo "FAIL: the finished run kept no restart"; exit 1; }
[[ ! -f $work/ext.h5.ckpt ]] || { echo "FAIL: the finished run left its checkpoint"; exit 1; }
"$tumbler" run "$work/short.toml" --out "$work/ext.h5" --extend 0.4 --quiet > "$work/extend.log"
[[ -f $work/ext.h5.restart && ! -f $work/ext.h5.partial ]] || { echo "FAIL: the extended run is not finished with a restart"; exit 1; }
/usr/bin/python3 - "$work/long.h5" "$work/ext.h5" <<'PY'
import sys
import h5py
import numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
compared = 0
for group in ("series", "drift", "drift_early", "drift_late", "drift_state", "trajectories", "trajectory_starts"):
    for name in a[group]:
        x, y = a[group][name][()], b[group][name][()]
        if x.shape != y.shape or not np.array_equal(x, y, equal_nan=True):
            sys.exit(f"FAIL: /{group}/{name} differs between the long run and the extended one")
        compared += 1
last = lambda f: f["snapshots"][sorted(f["snapshots"])[-1]]
sa, sb = last(a), last(b)
assert sa.attrs["time"] == sb.attrs["time"] == 1.0, (sa.attrs["time"], sb.attrs["time"])
for name in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"):
    if not np.array_equal(sa[name][()], sb[name][()]):
        sys.exit(f"FAIL: the final snapshot's {name} differs")
for attr in ("I_inf", "I_inf_error", "angle_of_repose_deg", "drift_late_passes"):
    if a.attrs[attr] != b.attrs[attr]:
        sys.exit(f"FAIL: attribute {attr}: {a.attrs[attr]} in one go, {b.attrs[attr]} extended")
case = b.attrs["case_toml"]
case = case.decode() if isinstance(case, bytes) else case
assert "duration_s = 1" in case, "the extended run's case does not record its new duration"
resumed = b.attrs["resumed_by"]
resumed = resumed.decode() if isinstance(resumed, bytes) else resumed
assert "extended to 1" in resumed, resumed
print(f"extended run equals the one-go run: {compared} columns, the final snapshot and the results")
PY
# Refusals: an unfinished run, and a run without its restart.
expect_refused() {  # expect_refused WHAT PATTERN ARGS...
  local what=$1 pattern=$2
  shift 2
  if "$tumbler" "$@" > "$work/refused.log" 2>&1; then echo "FAIL: --extend accepted $what"; exit 1; fi
  grep -q "$pattern" "$work/refused.log" || { echo "FAIL: $what: expected '$pattern', got:"; cat "$work/refused.log"; exit 1; }
}
expect_refused "a bad value" "must be a finite number" run "$work/short.toml" --out "$work/ext.h5" --extend -1
rm "$work/ext.h5.restart"
expect_refused "a run without a restart" "no final restart" run "$work/short.toml" --out "$work/ext.h5" --extend 0.1
"$tumbler" run "$work/short.toml" --out "$work/stopped.h5" --stop-after 0.5 --quiet > /dev/null 2>&1 || true
[[ -f $work/stopped.h5.partial ]] && expect_refused "an unfinished run" "has not finished" run "$work/short.toml" --out "$work/stopped.h5" --extend 0.1
echo "extend: bit-identical to one longer run, refusals named"
