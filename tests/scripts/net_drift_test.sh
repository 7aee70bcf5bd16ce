#!/usr/bin/env bash
# scripts/net_drift.py on synthetic drift CSVs: an antisymmetric table nets zero; a known one gives
# its counts-weighted mean and the standard error sqrt(sum n var) / sum n; a drift-by-state table
# is refused.
#   net_drift_test.sh SCRIPT
set -euo pipefail
script=$1
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
header="x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,pass_period_small_s,pass_period_large_s,n_small,n_large"
printf '%s\n-0.01,0.0003,-0.0002,1e-8,4e-8,1,1,1,100,50\n0.01,-0.0003,0.0002,1e-8,4e-8,1,1,1,100,50\n' "$header" > "$work/mirror.csv"
out=$("$py" "$script" "$work/mirror.csv")
grep -q "small: +0.0 +- 7.1 um per pass (200 passes" <<< "$out" || fail "antisymmetric table: $out"
grep -q "large: +0.0 +- 20.0 um per pass (100 passes" <<< "$out" || fail "antisymmetric table: $out"
# small: (100*300 + 300*100) / 400 = 150 um; SE = sqrt(100*1e-8 + 300*1e-8) / 400 = 5 um.
printf '%s\n-0.01,0.0003,0,1e-8,1e-8,1,1,1,100,10\n0.01,0.0001,0,1e-8,1e-8,1,1,1,300,10\n' "$header" > "$work/known.csv"
out=$("$py" "$script" "$work/known.csv")
grep -q "small: +150.0 +- 5.0 um per pass (400 passes, 30.0 SE from zero)" <<< "$out" || fail "known table: $out"
printf 'c_large,%s\n0.1,-0.01,0.0003,0,1e-8,1e-8,1,1,1,100,10\n' "$header" > "$work/state.csv"
if "$py" "$script" "$work/state.csv" 2> "$work/err"; then fail "a drift-by-state table was taken"; fi
grep -q "drift-by-state" "$work/err" || fail "unclear refusal: $(cat "$work/err")"
echo PASS
