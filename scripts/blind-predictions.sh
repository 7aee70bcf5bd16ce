#!/usr/bin/env bash
# Blind predictions for the agreement study (docs/agreement.md): for every study run whose early
# drift window (entries 2-6 s) has closed, the reduced model's prediction from that table, with
# the settings of docs/agreement-settings.toml (200 cells, rtol 1e-6, atol 1e-9, the achieved
# fill, large share 0.5), appended to docs/agreement-blind.md with the run's simulated time at
# that moment, so the record shows it was made before the run ended. Runs already recorded
# (the same name and achieved fill) are skipped; nothing is ever rewritten.
#   scripts/blind-predictions.sh [RUN_DIR]      (default out/study)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-out/study}
record=docs/agreement-blind.md
tumbler=build/release/app/tumbler
if [[ ! -f $record ]]; then
  cat > "$record" <<'HDR'
# Blind predictions of the agreement study

Written by `scripts/blind-predictions.sh` from each study run's early drift window (entries
2–6 s), with the settings of `docs/agreement-settings.toml`, while the run was still going: the
"DEM t at record" column is how far the run had got. Appended, never edited; compared with the
DEM's own outcome in `docs/agreement.md`.

| run | recorded (UTC) | DEM t at record [s] | radius [m] | achieved fill | early passes | predicted pattern | I_inf | t_half [s] | git revision |
| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |
HDR
fi
for csv in "$dir"/*_drift_early.csv; do
  [[ -f $csv ]] || continue
  run=$(basename "$csv" _drift_early.csv)
  log=$dir/$run.log
  # The record names runs of out/study and out/paper-study by their name alone (as it always
  # has); a run of another folder (a repeat with another wall lattice, say) by folder/name.
  label=$run
  case $(basename "$dir") in study | paper-study) ;; *) label=$(basename "$dir")/$run ;; esac
  # The achieved fill from the run file (a killed run may not have flushed its log).
  # The run holds its file open: read it without HDF5's file lock (the attribute was written at
  # the start and never changes).
  file=$dir/$run.h5.partial
  [[ -f $file ]] || file=$dir/$run.h5   # finished
  fill=$(HDF5_USE_FILE_LOCKING=FALSE h5dump -a /achieved_fill "$file" 2>/dev/null |
    sed -n 's/^ *(0): *\([0-9.]*\).*/\1/p' || true)
  # Recorded already: the same run with the same settled bed. A run started again from scratch
  # whose bed settled differently (another order of sums) is another realization: a new row.
  awk -F' [|] ' -v r="| $label" -v f="$fill" '$1 == r && $5 == f { found = 1 } END { exit !found }' "$record" &&
    continue
  t=$(sed -n 's/.*at t = \([0-9.]*\) s; resume with --resume/\1/p' "$log" | tail -1)
  case_file=$dir/cases/$run.toml   # a sweep folder's own case (tumbler sweep expand)
  [[ -f $case_file ]] || case_file=$(ls cases/*/"$run".toml 2>/dev/null | head -1)
  radius=$(sed -n 's/^radius_m = \([0-9.]*\).*/\1/p' "$case_file")
  [[ -n $fill && -n $t && -n $radius ]] || { echo "skip $run: no fill/time/radius yet"; continue; }
  # The early window is closed once the run is well past its end (6 s + a few pass periods).
  awk -v t="$t" 'BEGIN { exit !(t >= 10) }' || { echo "skip $run: at t = $t s the early window may still be open"; continue; }
  passes=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) col[$k] = k; next }
                    { n += $col["n_small"] + $col["n_large"] } END { print n }' "$csv")
  json=$("$tumbler" predict --drift "$csv" --radius "$radius" --fill "$fill" --large-fraction 0.5 \
    --cells 200 --rtol 1e-6 --atol 1e-9 --json)
  pattern=$(sed -n 's/.*"pattern": *"\([^"]*\)".*/\1/p' <<<"$json")
  iinf=$(sed -n 's/.*"I_inf": *\([-0-9.eE+]*\).*/\1/p' <<<"$json")
  thalf=$(sed -n 's/.*"t_half_s": *\([-0-9.eE+]*\|null\).*/\1/p' <<<"$json")
  echo "| $label | $(date -u +%FT%TZ) | $t | $radius | $fill | $passes | $pattern | $iinf | $thalf | $(git rev-parse --short HEAD) |" >> "$record"
  echo "recorded $label: $pattern I_inf = $iinf"
done
