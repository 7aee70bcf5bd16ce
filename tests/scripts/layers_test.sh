#!/usr/bin/env bash
# The layers of docs/architecture.md: every project include of a library names only itself or a
# layer below it. (The targets' include paths already refuse an upward include at compile time;
# this names the offending line.)
# Usage: layers_test.sh SOURCE_DIR
set -euo pipefail
cd "$1"
allowed() {  # folder -> the include prefixes it may use
  case $1 in
    h5) echo "h5/" ;;
    dem/engine) echo "dem/engine/" ;;
    dem/io) echo "dem/engine/ dem/io/ h5/" ;;
    dem/analysis) echo "dem/engine/ dem/analysis/" ;;
    dem/tumbler) echo "dem/engine/ dem/io/ dem/analysis/ dem/tumbler/" ;;
    dem/peers) echo "dem/engine/ dem/io/ dem/analysis/ dem/tumbler/ dem/peers/" ;;
    reduced) echo "reduced/ h5/" ;;
    sweep) echo "dem/engine/ dem/io/ dem/analysis/ dem/tumbler/ h5/ reduced/ pipeline/ sweep/" ;;
  esac
}
bad=0
for layer in h5 dem/engine dem/io dem/analysis dem/tumbler dem/peers reduced sweep; do
  prefixes=$(allowed "$layer")
  while IFS= read -r hit; do
    file=${hit%%:*}
    inc=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"$hit")
    [[ $inc != */* ]] && continue  # a private header beside the source
    ok=0
    for p in $prefixes; do [[ $inc == "$p"* ]] && ok=1; done
    if ((ok == 0)); then
      echo "FAIL: $file includes \"$inc\": $layer may include only ${prefixes}"
      bad=1
    fi
  done < <(grep -rn '#include "' "$layer" --include=*.cpp --include=*.hpp || true)
done
((bad == 0)) && echo "layers: every include points down (h5, dem/engine, io, analysis, tumbler, peers, reduced, sweep)"
exit "$bad"
