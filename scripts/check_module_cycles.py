#!/usr/bin/env python3
"""Fail when a module of a workspace crate imports a module that imports it back, directly or
in a circle (issue 14: "no module imports another that imports it back").

    python3 scripts/check_module_cycles.py

A module is a file under crates/*/src or src/ (`foo.rs` or `foo/mod.rs` is module `foo`).
An edge a → b is a `use crate::b…` / `crate::b::` path in a, or `super::b` resolved against a's
parent. A parent's `mod child;` declaration and a child's `use super::Item` of an item defined in
the parent itself are the module tree, not imports, and are not counted.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def modules(src):
    mods = {}
    for p in src.rglob("*.rs"):
        rel = p.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] in ("mod", "lib", "main"):
            parts = parts[:-1]
        mods[tuple(parts)] = p.read_text()
    return mods


def resolve(mods, path):
    """Longest module prefix of `path` that is a module."""
    for n in range(len(path), 0, -1):
        if tuple(path[:n]) in mods:
            return tuple(path[:n])
    return None


def edges(mods):
    out = {m: set() for m in mods}
    for m, text in mods.items():
        text = re.sub(r"//.*", "", text)
        # expand `use crate::{a, b::c}` groups one level
        for g in re.finditer(r"\bcrate::\{([^}]*)\}", text):
            for item in g.group(1).split(","):
                item = item.strip().split(" as ")[0]
                if item:
                    t = resolve(mods, item.split("::"))
                    if t and t != m and not (m[: len(t)] == t):
                        out[m].add(t)
        for p in re.finditer(r"\bcrate::((?:[a-z_][a-z0-9_]*::)*[A-Za-z_][A-Za-z0-9_]*)", text):
            t = resolve(mods, p.group(1).split("::"))
            if t and t != m and not (m[: len(t)] == t):
                out[m].add(t)
        parent = m[:-1]
        for p in re.finditer(r"\bsuper::((?:[a-z_][a-z0-9_]*::)*[A-Za-z_][A-Za-z0-9_]*)", text):
            t = resolve(mods, list(parent) + p.group(1).split("::"))
            if t and t != m and t != parent and not (m[: len(t)] == t):
                out[m].add(t)
    return out


def cycles(graph):
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(comp)

    sys.setrecursionlimit(10000)
    for v in graph:
        if v not in index:
            strong(v)
    return found


def main():
    srcs = [d / "src" for d in sorted((ROOT / "crates").iterdir()) if (d / "src").is_dir()]
    srcs.append(ROOT / "src")
    bad = 0
    for src in srcs:
        for comp in cycles(edges(modules(src))):
            bad += 1
            names = ", ".join("::".join(c) or "(root)" for c in sorted(comp))
            print(f"cycle in {src.relative_to(ROOT)}: {names}")
    print(f"{len(srcs)} source trees checked, {bad} module cycles")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
