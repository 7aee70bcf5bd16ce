#!/usr/bin/env bash
# The long results study (docs/results.md): runs every case in cases/study/ until the settled
# test passes or its duration, round robin in chunks of wall time so all scenes advance
# together, each chunk resuming from the last one's checkpoint; JOBS runs at a time, one
# thread each. Safe to kill at any moment and to start again (later, or on another machine): a
# finished case is skipped, an unfinished one resumes. On a new machine it first restores the
# committed state (scripts/study-state.sh: save it before the machine goes, and commit study-state/).
#   scripts/study.sh [CHUNK_SECONDS] [JOBS] [PATTERN]   (default 1200, 1 and '*': all cases;
#   e.g. '*-f30-*' advances only the 30 % scenes); STUDY_DIR (default cases/study) picks the
#   folder of cases
# Outputs in out/study/; blind predictions from the early drift windows:
# scripts/blind-predictions.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
chunk=${1:-1200}
jobs=${2:-1}
pattern=${3:-*}
mkdir -p out/study
# On a new machine out/ is empty: continue from the committed state.
bash scripts/study-state.sh restore
# Background priority that holds: with autogroup scheduling (Linux's default on a desktop
# kernel, and on ours) `nice` acts only within the process's autogroup, and a study started in
# an autogroup of its own would get as much CPU as a benchmark (measured: 2-thread bench 3.6e6
# particle-steps/s beside the study at group nice 0, 1.4e7 at group nice 19). Lower the group.
echo 19 >/proc/self/autogroup 2>/dev/null || true
# A private copy of the binary: a rebuild in the work tree never swaps it under a running study.
# Renamed into place, so a second study (another STUDY_DIR) can start beside a running one: the
# running processes keep the old file (a plain cp onto it fails with "Text file busy"); the
# first study's later chunks run the new copy, as after a restart (each run records the
# revision that resumed it).
cp build/release/app/tumbler out/study/tumbler.new
mv -f out/study/tumbler.new out/study/tumbler
dir=${STUDY_DIR:-cases/study}   # e.g. cases/paper-study: the paper-scale runs
cases=("$dir"/$pattern.toml)
[[ -f ${cases[0]} ]] || { echo "no case matches $dir/$pattern.toml" >&2; exit 1; }
# Worker w takes cases w, w + JOBS, ...: each loops over its share until all of it is done.
worker() {
  local w=$1
  while :; do
    local pending=0
    for ((k = w; k < ${#cases[@]}; k += jobs)); do
      local case=${cases[k]}
      local name
      name=$(basename "$case" .toml)
      local out=out/study/$name.h5
      [[ -f $out || -f out/study/$name.failed ]] && continue   # complete, or failed (see its log)
      pending=1
      local resume=(--force)   # no checkpoint yet: start again (replaces a stray .partial)
      [[ -f $out.ckpt || -f $out.settle.ckpt ]] && resume=(--resume)
      echo "== $(date -u +%FT%TZ) $name ${resume[*]}"
      nice -n 19 out/study/tumbler run "$case" --out "$out" "${resume[@]}" --until-settled \
        --stop-after "$chunk" --quiet >>"out/study/$name.log" 2>&1 ||
        { echo "   $name failed: see out/study/$name.log"; touch "out/study/$name.failed"; }
    done
    [[ $pending == 0 ]] && return 0
  done
}
for ((w = 0; w < jobs; ++w)); do worker "$w" & done
wait
echo "study complete"
