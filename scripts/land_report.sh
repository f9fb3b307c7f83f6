#!/bin/bash
# Land a finished full report (the one carried in report-under-way/) in docs/verification/, refusing a report of
# another commit or one with a foreign record:
#
#   scripts/land_report.sh OUT     # OUT: the finished report's folder (docs/verification of its clean checkout)
#
# Checks that OUT/results.json is the report of report-under-way/COMMIT, from a clean tree, with no record of
# another commit or of a dirty tree (verification.report.foreign_records); then replaces docs/verification/ by OUT's
# files but its journal and task checkpoints (which git ignores) and removes report-under-way/, both staged in git.
# It commits nothing: the docs' result blocks and prose come next (it prints how). Exit 2, with nothing changed,
# when a check fails. LAND_ROOT: another repository to land in (the tests).
set -euo pipefail
code="$(cd "$(dirname "$0")/.." && pwd)"
root="${LAND_ROOT:-$code}"
out="${1:-}"
[ -n "$out" ] || { echo "usage: scripts/land_report.sh OUT (the finished report's docs/verification)" >&2; exit 2; }
out="$(cd "$out" 2>/dev/null && pwd)" || { echo "land_report: $1: no such folder" >&2; exit 2; }
[ -f "$out/results.json" ] || { echo "land_report: $out/results.json: no finished report there" >&2; exit 2; }
want="$(cat "$root/report-under-way/COMMIT" 2>/dev/null || true)"
[ -n "$want" ] || { echo "land_report: $root/report-under-way/COMMIT: no report is carried" >&2; exit 2; }
py="${PYTHON:-$code/.venv/bin/python}"
(cd "$code" && "$py" - "$out/results.json" "$want") <<'EOF'
import json
import sys

from verification.report import foreign_records

path, want = sys.argv[1], sys.argv[2]
results = json.load(open(path))
if results.get("commit") != want or results.get("dirty") is not False:
    print(f"land_report: {path} is the report of {results.get('commit')} (dirty: {results.get('dirty')}); the "
          f"carried report is of {want}, from a clean tree", file=sys.stderr)
    sys.exit(2)
foreign = foreign_records(results)
if foreign:
    print(f"land_report: {len(foreign)} records of {path} are not of {want} from a clean tree, e.g. "
          + "; ".join(foreign[:3]), file=sys.stderr)
    sys.exit(2)
print(f"land_report: {sum(len(c['runs']) for c in results['cases'])} records, every one of {want}")
EOF
cd "$root"
git rm -q -r --ignore-unmatch docs/verification report-under-way
rm -rf report-under-way
mkdir -p docs/verification
(cd "$out" && find . -path ./tasks -prune -o -type f ! -name 'journal*.jsonl' -print) | while read -r f; do
  mkdir -p "docs/verification/$(dirname "$f")"
  cp "$out/$f" "docs/verification/$f"
done
git add -A docs/verification
echo "land_report: docs/verification/ holds the report of $want and report-under-way/ is removed (staged, not"
echo "committed). Next: .venv/bin/python -m verification.doc_tables, then the docs' tests (tests/unit/test_docs.py and"
echo "the cases' tests) name the prose numbers to bring to the new report; then commit it all in one commit."
