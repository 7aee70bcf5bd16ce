#!/usr/bin/env bash
# Every `--json` output is strict JSON with one naming rule. Runs each command that has --json
# (sweep status and collect, export-lammps included)
# (compare-lammps needs a LAMMPS dump and is left out) and checks its stdout with
# tests/app/check_json.py: it parses with NaN and Infinity refused (NaN must be null), and every
# key that names a time ends in _s.
# Usage: json_outputs.sh TUMBLER SOURCE_DIR WORKDIR
set -euo pipefail
tumbler=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
check() {  # check NAME -- COMMAND...: the command's stdout must pass check_json.py
  local name=$1
  shift 2
  "$tumbler" "$@" > "$work/$name.json" 2> "$work/$name.log" ||
    { echo "FAIL: tumbler $* exited non-zero:"; cat "$work/$name.log"; exit 1; }
  python3 "$src/tests/app/check_json.py" "$work/$name.json" || { echo "FAIL: tumbler $*"; exit 1; }
}
check geometry -- geometry --fill 0.3 --json
check collide -- collide --d1-mm 2 --d2-mm 4 --json
check collide-wall -- collide --wall sphere --json
check predict -- predict --fill 0.3 --json
check predict-drift -- predict --drift "$src/cases/reduced/closure_f30.csv" --radius 0.07 --fill 0.3 --json
check phase -- phase --x-points 2 --y-points 2 --out "$work/phase.png" --json
check verify-reduced -- verify reduced --case symmetry --json
check verify-contact -- verify contact --json
check bench -- bench --scene loose --radius 0.02 --steps 20 --warmup 5 --repeat 1 --json
# Two short runs of the CI case (seeds 1 and 2), then combined.
sed -e 's/^duration_s = .*/duration_s = 0.05/' -e 's/^settle_s = .*/settle_s = 0.05/' "$src/cases/ci-smooth.toml" > "$work/short.toml"
check run-1 -- run "$work/short.toml" --out "$work/a.h5" --no-pictures --quiet --json
check run-2 -- run "$work/short.toml" --set run.seed=2 --out "$work/b.h5" --no-pictures --quiet --json
check combine -- combine "$work/a.h5" "$work/b.h5" --json
check export-lammps -- export-lammps "$work/short.toml" --out-dir "$work/deck" --quiet --json
# A sweep folder's states and table (no point run).
printf '[sweep]\nbase = "short.toml"\nname = "j-{fill}"\n[axes.fill]\n"tumbler.fill" = [0.3, 0.35]\n' > "$work/sweep.toml"
"$tumbler" sweep expand "$work/sweep.toml" --out-dir "$work/sweep" > /dev/null
check sweep-status -- sweep status "$work/sweep" --json
check sweep-collect -- sweep collect "$work/sweep" --json
# The run's summary on stdout, its log on stderr: the JSON names the run's output.
python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); assert j["completed"] and j["output"].endswith("a.h5"), j' "$work/run-1.json"
grep -q "settling" "$work/run-1.log" || { echo "FAIL: the run's log did not go to stderr"; exit 1; }
echo "every --json output is strict JSON with the naming rule"
