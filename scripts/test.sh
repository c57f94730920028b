#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages + Python venv), builds mvr with warnings as errors,
# and runs the whole test suite with CTest. Extra arguments go to ctest (e.g. -R render).
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/setup-debian.sh
if [ -f cmake/setup-venv.sh ]; then bash cmake/setup-venv.sh; fi
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$(nproc)"
ctest --preset ci "$@"
