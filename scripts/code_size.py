#!/usr/bin/env python3
"""The largest C++ files and functions under src/ (glad excluded): `python3 scripts/code_size.py [ROOT] [N]`.

A function is a definition that starts in column 0 (`ret name(...) {`, as mvr's sources are
formatted) and runs to the next `}` in column 0; lambdas and nested definitions count toward the
function they are in. Used for the size figures in issue notes."""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
top = int(sys.argv[2]) if len(sys.argv) > 2 else 5
files = [os.path.join(d, f) for d, _, fs in os.walk(os.path.join(root, "src")) if "glad" not in d
         for f in fs if f.endswith((".cpp", ".h"))]
sizes, funcs = [], []
head = re.compile(r"^[A-Za-z].*\)\s*(const)?\s*(override)?\s*\{\s*$")
for path in files:
    lines = open(path, encoding="utf-8").read().split("\n")
    sizes.append((len(lines) - (lines[-1] == ""), os.path.relpath(path, root)))
    i = 0
    while i < len(lines):
        line = lines[i]
        if head.match(line) and not line.startswith(("namespace", "struct", "class", "enum")):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("}"):
                j += 1
            funcs.append((j - i + 1, os.path.relpath(path, root) + ":" + re.sub(r"\(.*", "", line).split()[-1]))
            i = j
        i += 1
print("largest files:")
for n, p in sorted(sizes, reverse=True)[:top]:
    print(f"  {n:6d}  {p}")
print("largest functions:")
for n, p in sorted(funcs, reverse=True)[:top]:
    print(f"  {n:6d}  {p}")
