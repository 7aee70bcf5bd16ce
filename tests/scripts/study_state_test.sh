#!/usr/bin/env bash
# scripts/study-state.sh: a saved study restores byte for byte on an empty out folder, a run the
# folder already holds is never replaced, and neither a stray temporary checkpoint nor a picture
# is packed.
set -euo pipefail
script=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export STUDY_OUT=$work/out STUDY_STATE=$work/state
mkdir -p "$STUDY_OUT"
head -c 20000 /dev/urandom > "$STUDY_OUT/run-a.h5.ckpt"
head -c 5000 /dev/urandom > "$STUDY_OUT/run-a.h5.partial"
echo "log a" > "$STUDY_OUT/run-a.log"
echo "x,n" > "$STUDY_OUT/run-a_drift_early.csv"
head -c 300 /dev/urandom > "$STUDY_OUT/run-a.h5.ckpt.tmp"
head -c 300 /dev/urandom > "$STUDY_OUT/run-a_surface.png"   # pictures are not packed
head -c 7000 /dev/urandom > "$STUDY_OUT/run-b.h5"
echo "log b" > "$STUDY_OUT/run-b.log"
head -c 100 /dev/urandom > "$STUDY_OUT/run-ab.h5"   # a name that extends another's
(cd "$STUDY_OUT" && sha256sum run-a.h5.ckpt run-a.h5.partial run-a.log run-a_drift_early.csv \
  run-b.h5 run-b.log run-ab.h5) > "$work/sums"

bash "$script" save
[[ -f $STUDY_STATE/run-a.tar.xz && -f $STUDY_STATE/run-b.tar.xz && -f $STUDY_STATE/run-ab.tar.xz ]]
# Each archive holds its own run only.
[[ $(tar -tJf "$STUDY_STATE/run-a.tar.xz" | sort | tr '\n' ' ') == \
   "run-a.h5.ckpt run-a.h5.partial run-a.log run-a_drift_early.csv " ]] ||
  { echo "run-a archive holds: $(tar -tJf "$STUDY_STATE/run-a.tar.xz")"; exit 1; }

rm -rf "$STUDY_OUT"
bash "$script" restore
(cd "$STUDY_OUT" && sha256sum -c --quiet "$work/sums")
[[ ! -e $STUDY_OUT/run-a.h5.ckpt.tmp ]]

# A run already present is kept as it is.
echo "newer" > "$STUDY_OUT/run-b.log"
bash "$script" restore | grep -q "kept run-b"
[[ $(cat "$STUDY_OUT/run-b.log") == newer ]]
echo "study-state round trip: ok"
