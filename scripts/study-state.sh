#!/usr/bin/env bash
# Carries the long studies (sweeps run with `tumbler sweep run`, docs/sweeps.md) across machines:
# out/ is not committed, so a new machine starts without it; each sweep folder out/<sweep>/ is
# packed into study-state/<sweep>/: one <run>.tar.xz per run (its checkpoint, partial run file,
# log and outputs) and _sweep.tar.xz (the folder's sweep.toml, base.toml and cases/), which are
# committed (about 0.8 MB per 4,330-particle run while it runs, 1.7 MB once finished).
#   scripts/study-state.sh save       pack every run of every sweep folder in out/ (runs keep going)
#   scripts/study-state.sh restore    unpack every packed run that out/<sweep>/ does not hold yet
# Packing the files of a running sweep is safe: its `tumbler sweep task` processes are stopped
# while the files are copied, and the copy is then what a SIGKILL at that moment would leave,
# which a resume continues by design (the checkpoint is renamed into place; the partial file is
# trimmed to it). Restore never replaces a run that out/<sweep>/ already has.
# STUDY_OUT and STUDY_STATE override the two parent folders (tests).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${STUDY_OUT:-out}
state=${STUDY_STATE:-study-state}

# The runs in a folder: every name with a checkpoint, a partial or a finished run file.
runs_in() {
  local f
  for f in "$1"/*.h5.ckpt "$1"/*.h5.settle.ckpt "$1"/*.h5.partial "$1"/*.h5; do
    [[ -f $f ]] || continue
    f=$(basename "$f")
    echo "${f%%.h5*}"
  done | sort -u
}

# The `tumbler sweep task DIR ...` processes whose DIR lies in $out: only those are paused, never
# another study's on the same machine (nor one a paused study left stopped on purpose).
sweep_pids() {
  local pat="sweep ""task "   # assembled, so this script's own command line never matches
  local root pid dir
  root=$(realpath -m "$out")
  for pid in $(pgrep -f "$pat" || true); do
    dir=$(tr '\0' '\n' < "/proc/$pid/cmdline" 2>/dev/null | awk 'f { print; exit } $0 == "task" { f = 1 }') || continue
    [[ -n $dir ]] || continue
    [[ $dir == /* ]] || dir=$(readlink "/proc/$pid/cwd")/$dir
    [[ $(realpath -m "$dir") == "$root"/* ]] && echo "$pid"
  done
  return 0
}

save() {
  copy=$(mktemp -d)   # global: the EXIT trap removes it
  trap 'kill -CONT $(sweep_pids) 2>/dev/null || true; rm -rf "$copy"' EXIT
  local pids
  pids=$(sweep_pids)
  [[ -n $pids ]] && kill -STOP $pids
  local folder sweep name n=0
  for folder in "$out"/*/; do
    folder=${folder%/}
    [[ -f $folder/sweep.toml ]] || continue
    sweep=$(basename "$folder")
    mkdir -p "$copy/$sweep/_sweep"
    cp -pr "$folder/sweep.toml" "$folder/base.toml" "$folder/cases" "$copy/$sweep/_sweep/"
    for name in $(runs_in "$folder"); do
      mkdir -p "$copy/$sweep/$name"
      # The files of one run: <run>.h5*, .xmf, .log, .failed and its drift tables <run>_*.csv. Not
      # its pictures (0.5 MB a run): those worth keeping go to docs/figures.
      cp -p "$folder/$name".* "$copy/$sweep/$name"/ 2>/dev/null || true
      cp -p "$folder/$name"_*.csv "$copy/$sweep/$name"/ 2>/dev/null || true
      # Not the checkpoint being written, the one before the last, nor a lock left by a kill -9,
      # nor a finished run's final restart (--extend): the repository keeps what the docs need.
      rm -f "$copy/$sweep/$name/$name".h5.ckpt.tmp "$copy/$sweep/$name/$name".h5.ckpt.prev \
        "$copy/$sweep/$name/$name".h5.lock "$copy/$sweep/$name/$name".h5.restart
      n=$((n + 1))
    done
  done
  [[ -n $pids ]] && kill -CONT $pids
  for folder in "$copy"/*/; do
    sweep=$(basename "$folder")
    mkdir -p "$state/$sweep"
    for name in $(ls "$folder"); do
      (cd "$folder/$name" && tar -cJf - -- *) > "$state/$sweep/$name.tar.xz.tmp"
      mv "$state/$sweep/$name.tar.xz.tmp" "$state/$sweep/$name.tar.xz"
      [[ $name == _sweep ]] || echo "saved $sweep/$name ($(du -k "$state/$sweep/$name.tar.xz" | cut -f1) kB)"
    done
  done
  echo "saved $n runs from $out to $state/"
}

restore() {
  local folder sweep archive name
  for folder in "$state"/*/; do
    folder=${folder%/}
    [[ -f $folder/_sweep.tar.xz ]] || continue
    sweep=$(basename "$folder")
    mkdir -p "$out/$sweep"
    [[ -f $out/$sweep/sweep.toml ]] || tar -C "$out/$sweep" -xJf "$folder/_sweep.tar.xz"
    for archive in "$folder"/*.tar.xz; do
      name=$(basename "$archive" .tar.xz)
      [[ $name == _sweep ]] && continue
      if [[ -n $(runs_in "$out/$sweep" | grep -Fx "$name") ]]; then
        echo "kept $sweep/$name: $out/$sweep already holds it (remove its files there to restore the packed state)"
        continue
      fi
      tar -C "$out/$sweep" -xJf "$archive"
      echo "restored $sweep/$name"
    done
  done
}

case ${1:-} in
  save) save ;;
  restore) restore ;;
  *) echo "usage: scripts/study-state.sh save|restore" >&2; exit 2 ;;
esac
