#!/usr/bin/env bash
# Creates datasets-scripts/.venv with Debian's /usr/bin/python3 and installs exactly the packages
# pinned in datasets-scripts/requirements.lock plus the mvr_datasets package itself (editable).
# Idempotent: when the venv already matches the lock file (a hash of requirements.lock,
# pyproject.toml and the interpreter version is stored inside the venv) it does nothing: no pip,
# no network. Any mismatch rebuilds the venv from scratch, so it never drifts from the lock.
#   bash cmake/setup-venv.sh            # create or verify
#   bash cmake/setup-venv.sh --force    # rebuild unconditionally
# Needs the Debian packages python3, python3-venv and python3-pip (cmake/setup-debian.sh).
set -euo pipefail
# Importing the editable mvr_datasets (the checks below) must not write __pycache__ into the
# source tree (datasets-scripts/src); the CTest runs set the same (datasets-scripts/CMakeLists.txt).
export PYTHONDONTWRITEBYTECODE=1

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ds="$root/datasets-scripts"
venv="$ds/.venv"
lock="$ds/requirements.lock"
py="${MVR_BASE_PYTHON:-/usr/bin/python3}"
stamp="$venv/.mvr-lock-hash"
force=0
[ "${1:-}" = "--force" ] && force=1

log() { echo "setup-venv: $*"; }

[ -x "$py" ] || { log "error: $py not found (run cmake/setup-debian.sh)"; exit 1; }
[ -f "$lock" ] || { log "error: $lock not found"; exit 1; }

want="$( { "$py" -c 'import sys; print(sys.version)'; cat "$lock" "$ds/pyproject.toml"; } | sha256sum | cut -d' ' -f1)"

if [ "$force" -eq 0 ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] \
   && "$venv/bin/python" -c 'import mvr_datasets' 2>/dev/null; then
  log "up to date ($venv matches requirements.lock)"
  exit 0
fi

start=$(date +%s)
if [ -e "$venv" ]; then
  log "removing outdated $venv"
  rm -rf "$venv"
fi
log "creating $venv with $("$py" --version)"
"$py" -m venv "$venv"
vpy="$venv/bin/python"
export PIP_DISABLE_PIP_VERSION_CHECK=1
log "installing $(grep -c '==' "$lock") pinned packages from requirements.lock"
# --no-deps: the lock is complete, so nothing outside it can be pulled in; pip check verifies it.
"$vpy" -m pip install --no-deps --progress-bar off -q -r "$lock"
log "installing mvr_datasets (editable)"
"$vpy" -m pip install --no-deps --no-build-isolation --progress-bar off -q -e "$ds"
# setuptools leaves build metadata in the source tree; the installed copy is in the venv
rm -rf "$ds/src/mvr_datasets.egg-info" "$ds/build"
log "checking dependency consistency"
"$vpy" -m pip check
"$vpy" -c 'import mvr_datasets, numpy, openTSNE, umap, nibabel, tifffile, netCDF4, h5py, matplotlib, zarr, dask.array, distributed' >/dev/null
echo "$want" > "$stamp"
log "done in $(( $(date +%s) - start )) s; venv size $(du -sh "$venv" | cut -f1)"
