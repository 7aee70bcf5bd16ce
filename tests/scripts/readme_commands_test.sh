#!/usr/bin/env bash
# Every command the README shows exists and answers: each `tumbler SUBCOMMAND [SUBSUBCOMMAND]` in
# its code blocks prints its --help (exit 0, a usage line), and each scripts/ file it names is
# in the repository and parses (bash -n, python3 -m py_compile). A README that names a command
# the code no longer has fails here.
# Usage: readme_commands_test.sh TUMBLER README
set -euo pipefail
tumbler=$1 readme=$2
root=$(dirname "$readme")
n=0
# Subcommands: `tumbler WORD` and, for `verify`, the word after it.
while read -r cmd; do
  out=$("$tumbler" $cmd --help 2>&1) || { echo "FAIL: tumbler $cmd --help exited non-zero:"; echo "$out"; exit 1; }
  # Its own usage line: an unknown subcommand would print the root's help, also with exit 0.
  grep -q "^Usage: .*tumbler $cmd " <<<"$out" || { echo "FAIL: tumbler $cmd is not a command (its --help printed):"; echo "$out"; exit 1; }
  n=$((n + 1))
done < <(grep -oE '^ +tumbler (verify [a-z-]+|[a-z][a-z-]*)' "$readme" | sed 's/^ *tumbler //' | sort -u)
((n >= 10)) || { echo "FAIL: only $n tumbler commands found in $readme"; exit 1; }
m=0
while read -r script; do
  f=$root/$script
  [[ -f $f ]] || { echo "FAIL: the README names $script, which is not in the repository"; exit 1; }
  case $f in
    *.sh) bash -n "$f" || { echo "FAIL: $script does not parse"; exit 1; } ;;
    *.py) python3 -c "import ast, sys; ast.parse(open(sys.argv[1]).read())" "$f" ||
            { echo "FAIL: $script does not parse"; exit 1; } ;;
  esac
  m=$((m + 1))
done < <(grep -oE 'scripts/[A-Za-z0-9_.-]+\.(sh|py)' "$readme" | sort -u)
echo "README: $n tumbler commands answer --help, $m scripts exist and parse"
