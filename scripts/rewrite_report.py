"""Re-render docs/verification/ (report.md, index.html, figures) from its results.json, with the case texts
(title, about, reasons) as the modules now give them; numbers are untouched. Usage:
    .venv/bin/python scripts/rewrite_report.py [DIR]"""
import json
import os
import sys

from verification import cases
from verification.report import write_report

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "docs", "verification")
res = json.load(open(os.path.join(out, "results.json")))
for c in res["cases"]:
    mod = cases.load(c["name"])
    c.update(title=mod.TITLE, about=mod.ABOUT, tolerance_reason=dict(mod.REASON))
    c["failures"] = [f for f in c["failures"] if not f.startswith("figure:")]
write_report(res, out)
print("rewrote", out)
