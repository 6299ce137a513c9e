#!/usr/bin/env python3
"""Put the validation harness's rows into README.md.

    cargo test --release --workspace 2>&1 | python3 scripts/validation/update_readme.py

Reads the rows that `marsnet_validation::verify` prints for a stale table (lines starting
with "| `"), replaces the README rows of the same test and case, appends new ones, and keeps
the table sorted by test in the order the rows first appear.
"""
import pathlib
import sys

BEGIN, END = "<!-- validation:begin -->", "<!-- validation:end -->"


def key(row):
    # test | case | truth | expected | got | tolerance: the case may itself hold "|" (sin|γ|),
    # so it is everything between the first cell and the last four.
    cells = [c.strip() for c in row.strip().strip("|").split("|")]
    return cells[0], "|".join(cells[1:-4])


def main():
    new = [l.rstrip("\n") for l in sys.stdin if l.startswith("| `")]
    readme = pathlib.Path(__file__).resolve().parents[2] / "README.md"
    text = readme.read_text()
    head, rest = text.split(BEGIN + "\n", 1)
    table, tail = rest.split(END, 1)
    lines = table.splitlines()
    header = [l for l in lines if not l.startswith("| `")]
    rows = [l for l in lines if l.startswith("| `")]
    by_key = {key(r): r for r in rows}
    order = [key(r) for r in rows]
    for r in new:
        k = key(r)
        if k not in by_key:
            order.append(k)
        by_key[k] = r
    out = header + [by_key[k] for k in order]
    readme.write_text(head + BEGIN + "\n" + "\n".join(out) + "\n" + END + tail)
    print(f"{len(new)} rows given, table has {len(out) - len(header)} rows")


if __name__ == "__main__":
    main()
