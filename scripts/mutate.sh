#!/usr/bin/env bash
# Mutation testing on demand (not in CI; tests/mutation/README.md): applies each mutant of
# tests/mutation/mutants.txt to a scratch copy of the repository, builds the targets the mutant
# names, runs the tests it names and prints killed / survived, then a table.
#
#   bash scripts/mutate.sh [--scratch DIR] [--only REGEX] [--list FILE] [--jobs N]
#
# --scratch DIR   the scratch copy: a git worktree of HEAD made there (default /tmp/mvr-mutate), or
#                 an existing clean git checkout of this repository, configured and built once with
#                 the `ci` preset and ccache; every mutant is reverted with `git checkout -- FILE`
#                 before the next one, so the scratch copy ends clean.
# --only REGEX    run only the mutants whose id matches.
# A mutant is killed when its build fails ("killed (build)") or one of its tests fails; a mutant
# whose `find` text does not occur exactly once is reported as "invalid" (fix the list).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scratch=/tmp/mvr-mutate
only=""
list="$here/tests/mutation/mutants.txt"
jobs=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scratch) scratch="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --list) list="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n 2,16p "$0"; exit 0 ;;
    *) echo "mutate.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -f "$list" ]] || { echo "mutate.sh: no mutant list $list" >&2; exit 2; }

if [[ ! -e "$scratch" ]]; then
  git -C "$here" worktree add --detach "$scratch" HEAD >/dev/null
fi
[[ -z "$(git -C "$scratch" status --porcelain --untracked-files=no)" ]] ||
  { echo "mutate.sh: $scratch has uncommitted changes; use a clean checkout" >&2; exit 2; }
build="$scratch/build/ci"
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  (cd "$scratch" && cmake --preset ci -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache >/dev/null)
fi

log="$scratch/build/mutate"
mkdir -p "$log"
python3 - "$list" "$scratch" "$build" "$log" "$only" "$jobs" <<'PY'
import re, subprocess, sys, time
lst, scratch, build, log, only, jobs = sys.argv[1:]

def parse(path):
    muts, cur = [], {}
    for raw in open(path, encoding="utf-8"):
        line = raw.rstrip("\n")
        if line.startswith("#"):
            continue
        if not line.strip():
            if cur: muts.append(cur); cur = {}
            continue
        key, _, val = line.partition(":")
        cur[key.strip()] = val[1:] if val.startswith(" ") else val
    if cur: muts.append(cur)
    for m in muts:
        for k in ("id", "file", "find", "replace", "tests", "targets"):
            if k not in m: sys.exit(f"mutate.sh: mutant {m.get('id', '?')} lacks '{k}'")
    return muts

def run(cmd, out):
    with open(out, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n"); f.flush()
        return subprocess.run(cmd, cwd=scratch, stdout=f, stderr=subprocess.STDOUT).returncode

import signal
def _stop(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")
signal.signal(signal.SIGTERM, _stop)  # so the `finally` below restores the mutated file

muts = [m for m in parse(lst) if not only or re.search(only, m["id"])]
# Build every named target once on the unmutated tree, and check the named tests pass there.
targets = sorted({t for m in muts for t in m["targets"].split()})
print(f"building {', '.join(targets)} unmutated ...", flush=True)
if run(["nice", "-n", "5", "cmake", "--build", build, f"-j{jobs}", "--target", *targets], f"{log}/baseline.log"):
    sys.exit(f"mutate.sh: the unmutated build fails (see {log}/baseline.log)")
# The named tests must pass unmutated, or a "kill" would mean nothing: each distinct test set runs
# once on the clean build before any mutant (a mutant's binaries are rebuilt by the next build).
failing = set()
for regex in dict.fromkeys(m["tests"] for m in muts):
    if run(["ctest", "--test-dir", build, "-R", regex, "-j", jobs, "--no-tests=error"], f"{log}/baseline.log"):
        failing.add(regex)
        print(f"unmutated, these tests fail (their mutants are invalid): {regex}", flush=True)
results = []
for m in muts:
    path = f"{scratch}/{m['file']}"
    text = open(path, encoding="utf-8").read()
    n = text.count(m["find"])
    out = f"{log}/{m['id']}.log"
    open(out, "w").close()
    t0 = time.time()
    if n != 1:
        results.append((m, f"invalid ({n} matches)", 0.0)); print(f"{m['id']}: invalid ({n} matches)", flush=True); continue
    if m["tests"] in failing:
        results.append((m, "invalid (tests fail unmutated)", 0.0)); print(f"{m['id']}: its tests fail unmutated", flush=True); continue
    open(path, "w", encoding="utf-8").write(text.replace(m["find"], m["replace"], 1))
    try:
        if run(["nice", "-n", "5", "cmake", "--build", build, f"-j{jobs}", "--target", *m["targets"].split()], out):
            verdict = "killed (build)"
        else:
            rc = run(["ctest", "--test-dir", build, "-R", m["tests"], "-j", jobs, "--no-tests=error", "--output-on-failure"], out)
            verdict = "killed" if rc else "SURVIVED"
    finally:
        open(path, "w", encoding="utf-8").write(text)
    dt = time.time() - t0
    results.append((m, verdict, dt))
    print(f"{m['id']}: {verdict} ({dt:.0f} s)", flush=True)
# Rebuild the unmutated targets so the scratch build is not left holding the last mutant.
run(["nice", "-n", "5", "cmake", "--build", build, f"-j{jobs}", "--target", *targets], f"{log}/final.log")

print("\n| mutant | file | tests | result |\n|---|---|---|---|")
for m, v, _ in results:
    tests = m["tests"].replace("|", "\\|")  # a | inside a Markdown table cell
    print(f"| {m['id']} | {m['file']} | `{tests}` | {v} |")
valid = [r for r in results if not r[1].startswith("invalid")]
killed = sum(1 for r in valid if r[1].startswith("killed"))
print(f"\n{killed} of {len(valid)} valid mutants killed ({100.0 * killed / max(len(valid), 1):.0f} %), "
      f"{len(results) - len(valid)} invalid; logs in {log}")
PY
