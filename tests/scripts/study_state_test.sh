#!/usr/bin/env bash
# scripts/study-state.sh: a saved sweep folder restores byte for byte on an empty out folder (its
# sweep files and every run), a run the folder already holds is never replaced, and neither a
# stray temporary checkpoint, a restart nor a picture is packed.
set -euo pipefail
script=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export STUDY_OUT=$work/out STUDY_STATE=$work/state
s=$STUDY_OUT/s1
mkdir -p "$s/cases" "$STUDY_OUT/not-a-sweep"
echo "[sweep]" > "$s/sweep.toml"
echo "[case]" > "$s/base.toml"
echo "[case] a" > "$s/cases/run-a.toml"
head -c 20000 /dev/urandom > "$s/run-a.h5.ckpt"
head -c 5000 /dev/urandom > "$s/run-a.h5.partial"
echo "log a" > "$s/run-a.log"
echo "x,n" > "$s/run-a_drift_early.csv"
head -c 300 /dev/urandom > "$s/run-a.h5.ckpt.tmp"
head -c 300 /dev/urandom > "$s/run-a_surface.png"   # pictures are not packed
head -c 7000 /dev/urandom > "$s/run-b.h5"
head -c 700 /dev/urandom > "$s/run-b.h5.restart"    # nor a finished run's restart
echo "log b" > "$s/run-b.log"
head -c 100 /dev/urandom > "$s/run-ab.h5"   # a name that extends another's
head -c 100 /dev/urandom > "$STUDY_OUT/not-a-sweep/x.h5"   # a folder without sweep.toml is no sweep
(cd "$s" && sha256sum sweep.toml base.toml cases/run-a.toml run-a.h5.ckpt run-a.h5.partial run-a.log \
  run-a_drift_early.csv run-b.h5 run-b.log run-ab.h5) > "$work/sums"

# A sweep task of another folder on this machine, stopped on purpose: save must leave it stopped
# (it pauses and continues only the tasks of the sweeps it packs). One of this folder's tasks is
# paused while the files are copied and running again afterwards.
mkdir -p "$work/elsewhere"
bash -c 'exec -a "tumbler sweep task '"$work"'/elsewhere 0 --stop-after 60" sleep 60' &
foreign=$!
bash -c 'exec -a "tumbler sweep task '"$s"' 0 --stop-after 60" sleep 60' &
own=$!
trap 'kill -9 $foreign $own 2>/dev/null || true; rm -rf "$work"' EXIT
sleep 0.2
kill -STOP "$foreign"
bash "$script" save
[[ $(ps -o stat= -p "$foreign") == T* ]] || { echo "save continued another sweep's stopped task"; exit 1; }
[[ $(ps -o stat= -p "$own") != T* ]] || { echo "save left its own sweep's task stopped"; exit 1; }
kill -9 "$foreign" "$own" 2>/dev/null || true
st=$STUDY_STATE/s1
[[ -f $st/run-a.tar.xz && -f $st/run-b.tar.xz && -f $st/run-ab.tar.xz && -f $st/_sweep.tar.xz ]]
[[ ! -e $STUDY_STATE/not-a-sweep ]] || { echo "a folder without sweep.toml was packed"; exit 1; }
# Each archive holds its own run only.
[[ $(tar -tJf "$st/run-a.tar.xz" | sort | tr '\n' ' ') == \
   "run-a.h5.ckpt run-a.h5.partial run-a.log run-a_drift_early.csv " ]] ||
  { echo "run-a archive holds: $(tar -tJf "$st/run-a.tar.xz")"; exit 1; }
[[ $(tar -tJf "$st/run-b.tar.xz" | sort | tr '\n' ' ') == "run-b.h5 run-b.log " ]] ||
  { echo "run-b archive holds: $(tar -tJf "$st/run-b.tar.xz")"; exit 1; }

rm -rf "$STUDY_OUT"
bash "$script" restore
(cd "$s" && sha256sum -c --quiet "$work/sums")
[[ ! -e $s/run-a.h5.ckpt.tmp ]]

# A run already present is kept as it is.
echo "newer" > "$s/run-b.log"
bash "$script" restore | grep -q "kept s1/run-b"
[[ $(cat "$s/run-b.log") == newer ]]
echo "study-state round trip: ok"
