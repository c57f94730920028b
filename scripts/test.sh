#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine (packages + Python venv), builds mvr with warnings as errors,
# and runs the whole test suite with CTest. Extra arguments go to ctest (e.g. -R render).
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/setup-debian.sh
if [ -f cmake/setup-venv.sh ]; then bash cmake/setup-venv.sh; fi
# The ManiVault plugins and their tests (label manivault) are built when a ManiVault v1.2 SDK is
# found: $ManiVault_DIR, or the install location docs/manivault.md suggests.
mv_args=()
for d in "${ManiVault_DIR:-}" /opt/manivault/install/cmake/mv; do
  if [ -n "$d" ] && [ -f "$d/ManiVaultConfig.cmake" ]; then
    mv_args=("-DManiVault_DIR=$d")
    echo "test.sh: ManiVault SDK in $d: the ManiVault plugins and their tests are built"
    break
  fi
done
if [ ${#mv_args[@]} -eq 0 ]; then
  echo "test.sh: no ManiVault SDK (ManiVault_DIR unset, none in /opt/manivault): the ManiVault plugins and their tests are not built (docs/manivault.md)"
fi
cmake --preset ci "${mv_args[@]}" >/dev/null
cmake --build --preset ci -j "$(nproc)"
ctest --preset ci "$@"
# The fuzz suite (tests/fuzz, label fuzz): a separate clang build with libFuzzer, ASan, UBSan and
# LeakSanitizer; each target runs MVR_FUZZ_SECONDS (default 20 s) on the committed corpus, and a
# crash or a leak fails the run (the input is kept under build/fuzz/artifacts).
cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DMVR_FUZZ_SECONDS="${MVR_FUZZ_SECONDS:-20}" >/dev/null
cmake --build build/fuzz -j "$(nproc)"
ctest --test-dir build/fuzz -L fuzz -j "$(nproc)" --output-on-failure
