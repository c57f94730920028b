"""The table of a mutmut run (scripts/mutate_py.sh): run in the scratch folder after `mutmut run`.

Reads mutmut's per-file results (mutants/src/mvr_datasets/<module>.py.meta: the exit code of the
tests for every mutant), keeps the mutants that match the globs the run was given, and prints, per module, how many mutants were killed, survived, timed out
or had no test that calls the mutated function, a total with the kill rate, a Markdown copy of the
table for tests/mutation/RESULTS.md, and the diff of every mutant that was not killed.
"""
from __future__ import annotations

import argparse
import fnmatch
import json
import subprocess
import sys
from pathlib import Path

# mutmut 3.8.1's meaning of the exit codes (mutmut/stats.py: status_by_exit_code); anything else
# is "suspicious" there and counted as "other" here.
STATUS = {1: "killed", 3: "killed", 0: "survived", 5: "no tests", 33: "no tests", 34: "skipped",
          36: "timeout", -24: "timeout", 24: "timeout", 152: "timeout", 255: "timeout",
          37: "type check", -11: "segfault", -9: "segfault", None: "not checked"}
COLUMNS = ["killed", "survived", "timeout", "no tests", "other"]


def column(code) -> str:
    s = STATUS.get(code, "other")
    return s if s in COLUMNS else ("killed" if s in ("segfault", "type check") else "other")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("mutants", nargs="+", help="the globs given to mutmut run (mvr_datasets.<module>.<...>)")
    ap.add_argument("--seconds", type=int, default=None)
    a = ap.parse_args()
    rows, not_killed = [], []
    modules = list(dict.fromkeys(g.split(".")[1] + ".py" for g in a.mutants))
    for mod in modules:
        meta = Path("mutants/src/mvr_datasets") / f"{mod}.meta"
        if not meta.exists():
            print(f"mutate_py: error: {meta} not written (mutmut made no mutants of {mod}?)", file=sys.stderr)
            return 1
        globs = [g for g in a.mutants if g.split(".")[1] + ".py" == mod]
        codes = {k: v for k, v in json.loads(meta.read_text())["exit_code_by_key"].items()
                 if any(fnmatch.fnmatchcase(k, g) for g in globs)}
        n = {c: 0 for c in COLUMNS}
        for name, code in sorted(codes.items()):
            c = column(code)
            n[c] += 1
            if c != "killed":
                not_killed.append((mod, name, c))
        rows.append((mod, len(codes), n))
    tot = {c: sum(r[2][c] for r in rows) for c in COLUMNS}
    total = sum(r[1] for r in rows)
    w = max(len(r[0]) for r in rows + [("total", 0, {})])
    head = f"{'module':<{w}}  {'mutants':>7}  " + "  ".join(f"{c:>8}" for c in COLUMNS)
    print(head)
    for mod, m, n in rows + [("total", total, tot)]:
        print(f"{mod:<{w}}  {m:>7}  " + "  ".join(f"{n[c]:>8}" for c in COLUMNS))
    rate = 100.0 * tot["killed"] / total if total else 0.0
    print(f"killed {tot['killed']} of {total} mutants ({rate:.1f} %)"
          + (f" in {a.seconds} s" if a.seconds is not None else ""))
    print("\nMarkdown:\n")
    print("| module | mutants | " + " | ".join(COLUMNS) + " |")
    print("|---|---:|" + "---:|" * len(COLUMNS))
    for mod, m, n in rows + [("**total**", total, tot)]:
        print(f"| {mod} | {m} | " + " | ".join(str(n[c]) for c in COLUMNS) + " |")
    if not_killed:
        print(f"\nNot killed ({len(not_killed)}):")
        for mod, name, c in not_killed:
            diff = subprocess.run([sys.executable, "-c", "import sys; from mutmut.__main__ import cli; "
                                   "sys.argv[0] = 'mutmut'; cli()", "show", name],
                                  capture_output=True, text=True).stdout
            print(f"\n## {name} ({c})")
            print("\n".join(l for l in diff.splitlines() if l.startswith(("+", "-")) and
                            not l.startswith(("+++", "---"))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
