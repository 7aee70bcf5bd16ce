#!/usr/bin/env bash
# `cmake --install` puts the binary and the docs under a prefix, and the installed binary runs and
# says its version. Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
for f in bin/tumbler share/doc/tumbler/README.md share/doc/tumbler/CITATION.cff \
         share/doc/tumbler/docs/architecture.md share/doc/tumbler/docs/case-files.md; do
  [[ -e $prefix/$f ]] || { echo "FAIL: cmake --install left no $f"; exit 1; }
done
version=$("$prefix/bin/tumbler" --version)
[[ $version == tumbler\ * ]] || { echo "FAIL: the installed tumbler --version printed '$version'"; exit 1; }
echo "installed: bin/tumbler ($version), README, CITATION.cff, docs/"
