#!/bin/bash
# How long `fdem info` and `fdem run` take to refuse a bad scene file (a benchmark script: it prints seconds), in each
# checkout given (absolute paths), alternating, five rounds:   bash scripts/refuse_time.sh CHECKOUT [CHECKOUT ...]
# Each checkout's code runs (python -m from its root) under this checkout's .venv, or $PYTHON. Prints one line per
# checkout and command with its five times in s (the refused run's folder would be /tmp/refused_run).
set -eu
here="$(cd "$(dirname "$0")/.." && pwd)"
py="${PYTHON:-$here/.venv/bin/python}"

for round in 1 2 3 4 5; do
  for tree in "$@"; do
    cd $tree
    for cmd in info run; do
      s=$(date +%s.%N); "$py" -m fdem.cli $cmd tests/bad_scenes/unknown_top_key.toml $( [ $cmd = run ] && echo --out /tmp/refused_run ) > /dev/null 2>&1 || true; e=$(date +%s.%N)
      echo "$tree $cmd $(echo "$e - $s" | bc)"
    done
  done
done | sort | awk '{k=$1" "$2; a[k]=a[k]" "$3} END {for (k in a) print k, a[k]}'
