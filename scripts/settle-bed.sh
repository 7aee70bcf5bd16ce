#!/usr/bin/env bash
# Settles a case's bed and writes it for `tumbler bench --bed`, in resumable chunks of wall time
# (`--stop-after` stops the settle at its next 2000-step chunk point), so that a bed too big to
# settle in one sitting (cases/beds/) settles across restarts: safe to kill and to start again. Done when BED exists; the run file and log go beside it.
#   scripts/settle-bed.sh CASE BED [CHUNK_SECONDS]   (default 1200)
set -euo pipefail
cd "$(dirname "$0")/.."
case_file=$1 bed=$2 chunk=${3:-1200}
[[ -f $case_file ]] || { echo "no case file $case_file" >&2; exit 1; }
mkdir -p "$(dirname "$bed")"
out=${bed%.txt}.h5
# A private copy of the binary (as docs/sweeps.md advises): a rebuild never swaps it under the run.
cp build/release/app/tumbler "$out.tumbler.new"
mv -f "$out.tumbler.new" "$out.tumbler"
echo 19 >/proc/self/autogroup 2>/dev/null || true   # background priority (see docs/sweeps.md)
while [[ ! -f $bed ]]; do
  resume=(--force)
  [[ -f $out.ckpt || -f $out.settle.ckpt ]] && resume=(--resume)
  echo "== $(date -u +%FT%TZ) $case_file ${resume[*]}"
  nice -n 19 "$out.tumbler" run "$case_file" --out "$out" "${resume[@]}" --save-bed "$bed" \
    --stop-after "$chunk" --quiet >>"${bed%.txt}.log" 2>&1 || (($? == 3))  # 3: stopped, resumable
done
echo "bed written: $bed"
