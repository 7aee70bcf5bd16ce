#!/usr/bin/env bash
# Carries the long study (scripts/study.sh) across machines: out/ is not committed, so a new
# machine starts without it; each run's checkpoint, partial run file, log and outputs are packed
# into study-state/<run>.tar.xz, which is committed (about 0.8 MB per 4,330-particle run while it
# runs, 1.7 MB once finished).
#   scripts/study-state.sh save       pack every run in out/study (the study keeps running)
#   scripts/study-state.sh restore    unpack every packed run that out/study does not hold yet
# Packing the files of a running study is safe: its tumbler processes are stopped while the files
# are copied, and the copy is then what a SIGKILL at that moment would leave, which --resume
# continues by design (the checkpoint is renamed into place; the partial file is trimmed to it).
# Restore never replaces a run that out/study already has.
# STUDY_OUT and STUDY_STATE override the two folders (tests).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${STUDY_OUT:-out/study}
state=${STUDY_STATE:-study-state}

# The runs in a folder: every name with a checkpoint, a partial or a finished run file.
runs_in() {
  local f
  for f in "$1"/*.h5.ckpt "$1"/*.h5.partial "$1"/*.h5; do
    [[ -f $f ]] || continue
    f=$(basename "$f")
    echo "${f%%.h5*}"
  done | sort -u
}

study_pids() {
  local pat="$out/tum""bler"   # assembled, so this script's own command line never matches
  pgrep -f "^$pat run " || true
}

save() {
  mkdir -p "$state"
  copy=$(mktemp -d)   # global: the EXIT trap removes it
  trap 'kill -CONT $(study_pids) 2>/dev/null || true; rm -rf "$copy"' EXIT
  local pids
  pids=$(study_pids)
  [[ -n $pids ]] && kill -STOP $pids
  local name n=0
  for name in $(runs_in "$out"); do
    mkdir -p "$copy/$name"
    # The files of one run: <run>.h5*, .xmf, .log, .failed and its drift tables <run>_*.csv. Not
    # its pictures (0.5 MB a run): those worth keeping go to docs/figures.
    cp -p "$out/$name".* "$copy/$name"/ 2>/dev/null || true
    cp -p "$out/$name"_*.csv "$copy/$name"/ 2>/dev/null || true
    # Not the checkpoint being written, the one before the last, nor a lock left by a kill -9.
    # Nor a finished run's final restart (--extend): the repository keeps what the docs need.
    rm -f "$copy/$name/$name".h5.ckpt.tmp "$copy/$name/$name".h5.ckpt.prev "$copy/$name/$name".h5.lock "$copy/$name/$name".h5.restart
    n=$((n + 1))
  done
  [[ -n $pids ]] && kill -CONT $pids
  for name in $(ls "$copy"); do
    (cd "$copy/$name" && tar -cJf - -- *) > "$state/$name.tar.xz.tmp"
    mv "$state/$name.tar.xz.tmp" "$state/$name.tar.xz"
    echo "saved $name ($(du -k "$state/$name.tar.xz" | cut -f1) kB)"
  done
  echo "saved $n runs from $out to $state/"
}

restore() {
  mkdir -p "$out"
  local archive name
  for archive in "$state"/*.tar.xz; do
    [[ -f $archive ]] || continue
    name=$(basename "$archive" .tar.xz)
    if [[ -n $(runs_in "$out" | grep -Fx "$name") ]]; then
      echo "kept $name: $out already holds it (remove its files there to restore the packed state)"
      continue
    fi
    tar -C "$out" -xJf "$archive"
    echo "restored $name"
  done
}

case ${1:-} in
  save) save ;;
  restore) restore ;;
  *) echo "usage: scripts/study-state.sh save|restore" >&2; exit 2 ;;
esac
