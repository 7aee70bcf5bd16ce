#!/usr/bin/env bash
# tumbler predict --state-departures refuses a source of another bed: a copy of a run file whose
# case says fill 0.5 lends nothing to the fill-0.3 run, naming both; --override takes it.
#   state_departures_bed_test.sh TUMBLER RUN.h5
set -euo pipefail
tumbler=$1 run=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cp "$run" "$work/other.h5"
/usr/bin/python3 - "$work/other.h5" <<'PY'
import re, sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    text = f.attrs["case_toml"]
    text = text.decode() if isinstance(text, bytes) else text
    new, n = re.subn(r"(?m)^fill = 0\.3$", "fill = 0.5", text)
    assert n == 1, "no 'fill = 0.3' line in the case"
    f.attrs["case_toml"] = new
PY
if "$tumbler" predict --drift "$run" --drift-group drift_early --state-departures "$work/other.h5" > "$work/out" 2>&1; then
  fail "a source of another fill was taken: $(cat "$work/out")"
fi
grep -q "is another bed: R = 0.02 m, fill 0.5 against 0.02 m, 0.3" "$work/out" || fail "unclear refusal: $(cat "$work/out")"
"$tumbler" predict --drift "$run" --drift-group drift_early --state-departures "$work/other.h5" --override > "$work/out" 2>&1 \
  || fail "--override did not take it: $(cat "$work/out")"
grep -q "x only + departures by state of" "$work/out" || fail "no borrowed drift reported: $(cat "$work/out")"
echo PASS
