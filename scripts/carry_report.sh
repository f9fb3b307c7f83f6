#!/bin/bash
# Carry an unfinished full report (`fdem verify --resume`) from one machine session to the next, where nothing but
# the repository survives: its journal (the finished tasks) and the long tasks' checkpoints, packed into the
# repository's report-under-way/ folder (report-under-way/README.md says which commit and how to go on).
#
#   scripts/carry_report.sh save OUT     # pack OUT/journal.jsonl and OUT/tasks/ into report-under-way/, with OUT's commit
#   scripts/carry_report.sh restore OUT  # unpack them into OUT (a clean checkout of that commit's docs/verification)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
dest="${CARRY_DIR:-$here/report-under-way}"     # CARRY_DIR: another folder (the tests)
case "${1:-}:${2:-}" in
  save:?*)
    out="$2"
    [ -f "$out/journal.jsonl" ] || { echo "carry_report: $out/journal.jsonl: no journal to carry" >&2; exit 2; }
    commit="$(git -C "$out" rev-parse HEAD)"
    mkdir -p "$dest"
    tmp="$dest/state.tar.xz.tmp"
    # a checkpoint is replaced by a rename, so tar reads a whole one; a journal line being written is dropped on resume
    tar -C "$out" --exclude='*.tmp' -cf - journal.jsonl $( [ -d "$out/tasks" ] && echo tasks ) | xz -T2 -6 > "$tmp"
    mv "$tmp" "$dest/state.tar.xz"
    echo "$commit" > "$dest/COMMIT"
    echo "carry_report: $(wc -l < "$out/journal.jsonl") finished tasks and $(ls "$out/tasks" 2>/dev/null | wc -l) checkpoints of $commit in $dest ($(du -h "$dest/state.tar.xz" | cut -f1))"
    ;;
  restore:?*)
    out="$2"
    [ -f "$dest/state.tar.xz" ] || { echo "carry_report: $dest/state.tar.xz: nothing carried" >&2; exit 2; }
    want="$(cat "$dest/COMMIT")"
    probe="$out"       # OUT may not exist yet: its checkout is that of its nearest existing folder
    while [ ! -d "$probe" ]; do probe="$(dirname "$probe")"; done
    have="$(git -C "$probe" rev-parse HEAD 2>/dev/null || echo "no git checkout")"
    [ "$want" = "$have" ] || { echo "carry_report: $out is at $have; the carried report is of $want: check that out first" >&2; exit 2; }
    mkdir -p "$out"
    xz -dc "$dest/state.tar.xz" | tar -C "$out" -xf -
    echo "carry_report: $(wc -l < "$out/journal.jsonl") finished tasks and $(ls "$out/tasks" 2>/dev/null | wc -l) checkpoints of $want restored into $out"
    ;;
  *)
    echo "usage: scripts/carry_report.sh save|restore OUT (OUT: the report's folder, docs/verification of its checkout)" >&2
    exit 2
    ;;
esac
