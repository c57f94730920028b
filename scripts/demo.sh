#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds mvr, generates the default phantom scene and runs the
# main job on it: describe it, then (once the renderer exists) render it headless in every mode
# into out/demo/ and print a table of mode, size and ms per frame.
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/setup-debian.sh
cmake --preset dev >/dev/null
cmake --build --preset dev -j "$(nproc)" --target mvr
MVR=build/dev/src/app/mvr
OUT=out/demo
mkdir -p "$OUT"
"$MVR" phantom --out "$OUT/phantom" --size 64 --dims 8 --seed 1
"$MVR" info "$OUT/phantom/scene.json"
if "$MVR" render --help >/dev/null 2>&1; then
  "$MVR" demo --scene "$OUT/phantom/scene.json" --out "$OUT" --size 512x512
fi
