#!/usr/bin/env bash
# Mutation testing of the Python package (datasets-scripts/src/mvr_datasets) with mutmut: every
# small change mutmut makes to the modules below must make one of the pytest tests that run the
# changed function fail. Run on demand, not in CI (tests/mutation/README.md, "Python").
#   bash scripts/mutate_py.sh                       # the selection below (about 22 min on 2 busy cores)
#   bash scripts/mutate_py.sh --only 'pyramid|prepare'  # modules whose name matches (grep -E)
#   bash scripts/mutate_py.sh --scratch DIR --jobs N    # scratch folder (default build/mutmut-py), workers
# Prints killed / survived / timeout / no tests per module, a total, and the diff of every survivor.
# Exit status: 0 when the run completed (survivors are reported, not an error), 1 when it could not run.
#
# How it is set up, and why (mutmut 3 tests a copy, `mutants/`, and records which tests call which
# function through trampolines it puts into that copy):
# * The run happens in a scratch copy of datasets-scripts (src/, tests/, pyproject.toml) with a
#   generated setup.cfg holding the [mutmut] settings; the work tree is not touched.
# * The tests must import the mutated copy: mutmut puts <cwd>/mutants/src (also ./ and ./source)
#   first on sys.path, so it has to run in a folder whose src/ holds the package. Run from the
#   repository root with source_paths = datasets-scripts/src, the copy mutants/datasets-scripts/src
#   is never on sys.path, the tests import the editable install (a .pth naming
#   datasets-scripts/src) and mutmut stops: "could not find any test case for any mutant".
#   Tests that start `python -m mvr_datasets` in a subprocess also run the original code; they
#   neither record nor kill anything and are left out of the selection below.
# * Each mutant's tests run in a process forked from mutmut's fork server (process_isolation =
#   forkserver), which has only collected the tests. Forked from mutmut's main process (the
#   default), which ran the whole selection first, every test that computes a dask array hung
#   until the timeout (150 s each: a process forked while other threads run can deadlock).
# * mutmut and its own dependencies are pinned in datasets-scripts/tools/mutmut-requirements.txt and
#   installed with --no-deps into <scratch>/../mutmut-py-site (PYTHONPATH), so datasets-scripts/.venv
#   stays exactly requirements.lock (and its pytest does not load their plugins in CI).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ds="$root/datasets-scripts"
scratch="$root/build/mutmut-py"
only=""
jobs=2
while [ $# -gt 0 ]; do
  case "$1" in
    --only) only="$2"; shift 2 ;;
    --scratch) scratch="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "mutate_py.sh: unknown argument $1 (see --help)" >&2; exit 1 ;;
  esac
done

# module (under src/mvr_datasets) | the functions whose mutants are run (globs; * = all) | the
# tests that exercise them in-process. mutmut makes mutants of every function of a listed module
# (about 2400 for these five); running all of them takes hours on two cores, so the run is limited
# to the functions that hold the logic whose results other code reads: the default TF's palette,
# cluster thickness and opacity interpolation, the channel preparation (background mask,
# normalisations), the pyramid level/ROI mapping, the crop parser, atomic output.
modules=(
  "default_tf.py|palette run_lengths _lerp|tests/test_default_tf.py"
  "prepare.py|background_mask normalise|tests/test_prepare.py"
  "pyramid.py|level_slices check_level spacing_of_level|tests/test_pyramid.py"
  "volume.py|parse_crop|tests/test_pyramid.py"
  "atomic.py|*|tests/test_atomic.py"
)

log() { echo "mutate_py: $*"; }

bash "$root/cmake/setup-venv.sh"
py="$ds/.venv/bin/python"
site="$(dirname "$scratch")/mutmut-py-site"
pins="$ds/tools/mutmut-requirements.txt"
want="$(sha256sum "$pins" | cut -d' ' -f1)"
if [ "$(cat "$site/.pins-hash" 2>/dev/null)" != "$want" ]; then
  log "installing mutmut (pinned, $pins) into $site"
  rm -rf "$site"
  PIP_DISABLE_PIP_VERSION_CHECK=1 "$py" -m pip install --no-deps --progress-bar off -q --target "$site" -r "$pins"
  echo "$want" > "$site/.pins-hash"
fi
export PYTHONPATH="$site${PYTHONPATH:+:$PYTHONPATH}"
export MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1
"$py" -c 'import mutmut, importlib.metadata as m; assert m.version("mutmut") == "3.8.1", m.version("mutmut")'

sel_modules=() sel_tests=() sel_mutants=()
for entry in "${modules[@]}"; do
  IFS='|' read -r mod funcs tests <<<"$entry"
  if [ -n "$only" ] && ! grep -Eq -- "$only" <<<"$mod"; then continue; fi
  sel_modules+=("$mod")
  read -ra farr <<<"$funcs"  # no pathname expansion of the "*"
  for f in "${farr[@]}"; do
    # mutant names: mvr_datasets.<module>.x_<function>__mutmut_<n> (methods: xǁClassǁmethod__mutmut_<n>)
    if [ "$f" = "*" ]; then sel_mutants+=("mvr_datasets.${mod%.py}.*"); else sel_mutants+=("mvr_datasets.${mod%.py}.x_${f}__mutmut_*"); fi
  done
  for t in $tests; do
    [[ " ${sel_tests[*]-} " == *" $t "* ]] || sel_tests+=("$t")
  done
done
[ ${#sel_modules[@]} -gt 0 ] || { log "error: no module matches --only '$only'"; exit 1; }

rm -rf "$scratch"
mkdir -p "$scratch"
cp -r "$ds/src" "$ds/tests" "$ds/pyproject.toml" "$scratch/"
find "$scratch" -name __pycache__ -prune -exec rm -rf {} +
{
  echo "[mutmut]"
  echo "source_paths = src"
  echo "process_isolation = forkserver"  # see the top of this file
  echo "only_mutate ="
  for m in "${sel_modules[@]}"; do echo "    src/mvr_datasets/$m"; done
  echo "pytest_add_cli_args_test_selection ="
  for t in "${sel_tests[@]}"; do echo "    $t"; done
  # the run reports its own summary; platformdirs (a textual dependency) is also a pytest plugin
  echo "pytest_add_cli_args ="
  echo "    -p"
  echo "    no:cacheprovider"
  echo "    -p"
  echo "    no:platformdirs"
} > "$scratch/setup.cfg"

log "modules: ${sel_modules[*]}"
log "mutants: ${sel_mutants[*]}"
log "tests: ${sel_tests[*]}"
log "scratch: $scratch ($jobs workers)"
start=$(date +%s)
set +e
(cd "$scratch" && "$py" -c 'import sys; from mutmut.__main__ import cli; sys.argv[0] = "mutmut"; cli()' \
   run --max-children "$jobs" "${sel_mutants[@]}") > "$scratch/run.log" 2>&1
rc=$?
set -e
secs=$(( $(date +%s) - start ))
if [ $rc -ne 0 ]; then
  tail -40 "$scratch/run.log"
  log "error: mutmut run failed (exit $rc); the whole log is $scratch/run.log"
  exit 1
fi
log "mutmut run done in ${secs} s (log: $scratch/run.log)"
(cd "$scratch" && "$py" "$root/scripts/mutate_py_report.py" --seconds "$secs" "${sel_mutants[@]}")
