#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds mvr, generates the default phantom scene and runs the
# main job on it: describe it, render it headless in every mode this build has into out/demo/,
# and print a table of mode, size and ms per frame (median of 3; the full-data modes: the first frame).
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
# Every mode, each to a PNG, with a timing table. A mode that fails to render stops the demo with a
# non-zero exit (mvr's error stays on stderr): the CLI has no distinct exit code for "mode not
# available" (a mode this build cannot render is an InputError, exit 2, like any bad input).
SIZE=512x512
printf '\n%-20s %-9s %12s   %s\n' mode size "ms/frame" image
for mode in $("$MVR" modes | awk '{print $1}'); do  # every row of the mode table
  if ! line=$("$MVR" render --scene "$OUT/phantom/scene.json" --mode "$mode" --size "$SIZE" --repeat 3 \
              --out "$OUT/$mode.png"); then
    echo "demo: rendering mode '$mode' failed (mvr's error is above)" >&2
    exit 1
  fi
  # Full-data modes report their first frame (the positions) apart from the cached repeats.
  ms=$(echo "$line" | sed -n -e 's/.*: \([0-9.]*\) ms per frame.*/\1/p' -e 's/.*: first frame \([0-9.]*\) ms.*/\1 (first)/p')
  printf '%-20s %-9s %12s   %s\n' "$mode" "$SIZE" "$ms" "$OUT/$mode.png"
done
