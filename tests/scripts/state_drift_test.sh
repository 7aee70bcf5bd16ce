#!/usr/bin/env bash
# scripts/state_drift.py on synthetic drift-by-state CSVs: bins with one drift give chi^2 = 0; two
# bins at 100 and 0 um/s with SE 10 and 5 um/s give the inverse-variance mean 20, chi^2 =
# 80^2/100 + 20^2/25 = 80 for 1 degree of freedom (a plain mean would give 125), P = erfc(sqrt 40)
# = 3.7e-19; departures from the pool (shares 0.2, 0.8: pool 20) +80 +- 8.9 and -20 +- 2.2 um/s;
# the pool takes every bin, by pass time; an x-only table is refused.
#   state_drift_test.sh SCRIPT
set -euo pipefail
script=$1
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
header="c_large,x_m,mean_dx_small_m,mean_dx_large_m,var_dx_small_m2,var_dx_large_m2,pass_period_s,pass_period_small_s,pass_period_large_s,n_small,n_large"
printf '%s\n0.3,-0.01,0,1e-4,5e-9,5e-9,1,1,1,100,100\n0.5,-0.01,0,1e-4,5e-9,5e-9,1,1,1,400,100\n' "$header" > "$work/same.csv"
out=$("$py" "$script" "$work/same.csv")
grep -q "chi^2 = 0.0 for 1 degrees of freedom (0 departures beyond 3 SE): P(no dependence gives this or more) = 1" <<< "$out" \
  || fail "one drift in both bins: $out"
printf '%s\n0.3,-0.01,0,1e-4,5e-9,5e-9,1,1,1,100,100\n0.5,-0.01,0,0,5e-9,5e-9,1,1,1,400,400\n' "$header" > "$work/apart.csv"
out=$("$py" "$script" "$work/apart.csv")
grep -q "chi^2 = 80.0 for 1 degrees of freedom (2 departures beyond 3 SE): P(no dependence gives this or more) = 3.7e-19" <<< "$out" \
  || fail "two bins 8 SE apart: $out"
grep -q "0.3  +100.0   +80.0 +-   8.9 (100)  0.5    +0.0   -20.0 +-   2.2 (400)$" <<< "$out" || fail "departures: $out"
# The pool is the model's: sum(n mean)/sum(n T) over every bin, also one short of --min-passes
# (bin 0.7, 20 large passes): large (100 1e-4 + 100 0 + 20 4e-4)/(100 + 100 3 + 20) = 42.9 um/s.
printf '%s\n0.3,-0.01,0,1e-4,5e-9,5e-9,1,1,1,100,100\n0.5,-0.01,0,0,5e-9,5e-9,3,1,3,100,100\n0.7,-0.01,0,4e-4,5e-9,5e-9,1,1,1,100,20\n' "$header" > "$work/pool.csv"
out=$("$py" "$script" "$work/pool.csv")
grep -q "^ -10.0     +42.9  0.3  +100.0   +57.1" <<< "$out" || fail "pool of every bin, by pass time: $out"
grep -q "0.7 " <<< "$out" && fail "a bin short of --min-passes was shown: $out"
printf 'x_m,mean_dx_small_m\n0.1,0\n' > "$work/xonly.csv"
if "$py" "$script" "$work/xonly.csv" 2> "$work/err"; then fail "an x-only table was taken"; fi
grep -q "not a drift-by-state table" "$work/err" || fail "unclear refusal: $(cat "$work/err")"
echo PASS
