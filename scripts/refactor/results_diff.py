#!/usr/bin/env python3
"""Compare summary.json `results` of two runs: values the old run has must be equal in the
new one; keys only in the new run are listed as added.

    scripts/refactor/results_diff.py OLD/summary.json NEW/summary.json
"""
import json
import sys


def walk(old, new, path, added, changed):
    if isinstance(old, dict) and isinstance(new, dict):
        for k in old:
            if k not in new:
                changed.append(f"{path}.{k}: removed")
            else:
                walk(old[k], new[k], f"{path}.{k}", added, changed)
        for k in new:
            if k not in old:
                added.append(f"{path}.{k}")
    elif isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new)):
            walk(a, b, f"{path}[{i}]", added, changed)
    elif old != new:
        changed.append(f"{path}: {old!r} -> {new!r}")


old = json.load(open(sys.argv[1]))["results"]
new = json.load(open(sys.argv[2]))["results"]
added, changed = [], []
walk(old, new, "results", added, changed)
# collapse list indices for the added-key summary
import re
kinds = sorted({re.sub(r"\[\d+\]", "[]", a) for a in added})
print("added:", ", ".join(kinds) if kinds else "none")
print("changed:", len(changed))
for c in changed[:20]:
    print("  ", c)
sys.exit(1 if changed else 0)
