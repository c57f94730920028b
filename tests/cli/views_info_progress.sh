#!/bin/sh
# CLI checks of `mvr render --view/--azimuth/--elevation/--zoom`, `mvr info` on every file kind and
# the progress output (a bar on a terminal, plain lines in a log). Called by tests/cli/CMakeLists.txt:
#   sh views_info_progress.sh CHECK MVR OUT_DIR GL_BACKEND SOURCE_DIR
set -u
check=$1 mvr=$2 out=$3 gl=$4 src=$5
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$out/$check" && mkdir -p "$out/$check" && cd "$out/$check" || exit 1
real="$src/tests/render/data/realdata/small_101D/scene.json" # a scene without a camera
cr=$(printf '\r')

case $check in
view)
  r() { "$mvr" render --scene "$real" --mode embedded --size 48x32 --gl "$gl" "$@" > /dev/null || fail "render $*"; }
  r --out default.png
  r --view iso --out iso.png
  cmp -s default.png iso.png || fail "the default camera is not --view iso fitted to the image"
  r --view +x --out px.png
  r --azimuth 90 --elevation 0 --out az90.png
  cmp -s px.png az90.png || fail "--view +x differs from --azimuth 90 --elevation 0"
  r --view -x --out mx.png
  ! cmp -s px.png mx.png || fail "--view +x and -x give the same image"
  r --view iso --zoom 2 --out zoom.png
  ! cmp -s iso.png zoom.png || fail "--zoom 2 changed nothing"
  for v in +y -y +z -z; do r --view "$v" --out "v$v.png"; done
  if "$mvr" render --scene "$real" --view diag --out bad.png > bad.log 2>&1; then fail "--view diag accepted"; fi
  grep -q -- '--view' bad.log || fail "the --view error does not name --view: $(cat bad.log)"
  if "$mvr" render --scene "$real" --elevation 95 --out bad.png > el.log 2>&1; then fail "--elevation 95 accepted"; fi
  grep -q -- '--elevation' el.log || fail "the --elevation error does not name it: $(cat el.log)"
  test ! -e bad.png || fail "a refused render wrote its image"
  ;;
info)
  ph="$src/tests/render/data/phantom-20-d3"
  "$mvr" info "$ph/mask.npy" > mask.log 2>&1 || fail "info on a mask: $(cat mask.log)"
  cat mask.log
  grep -q '^mask ' mask.log && grep -q 'masked (nonzero = background' mask.log && grep -q '20 x 20 x 20 voxels' mask.log \
    && grep -q 'validation OK' mask.log || fail "info does not describe the mask"
  "$mvr" info "$ph/embedding.npy" > emb.log 2>&1 && grep -q '^embedding ' emb.log || fail "info on an embedding: $(cat emb.log)"
  "$mvr" phantom --out p --size 6 --dims 12 > /dev/null || fail "phantom"
  "$mvr" info p/labels.npy > labels.log 2>&1 && grep -q 'not only 0/1' labels.log || fail "labels: $(cat labels.log)"
  "$mvr" info p/volume.nrrd > vol.log 2>&1 && grep -q '4 more dimensions (--all lists them)' vol.log \
    && ! grep -q '\[ 11\]' vol.log || fail "info without --all: $(cat vol.log)"
  "$mvr" info --all p/volume.nrrd > all.log 2>&1 && grep -q '\[ 11\] channel11' all.log \
    && ! grep -q 'more dimensions' all.log || fail "info --all: $(cat all.log)"
  "$mvr" info --all p/scene.json > scene.log 2>&1 && grep -q '\[ 11\] channel11' scene.log || fail "scene --all"
  # A hidden region (regions[].hidden) is marked; the others are not.
  sed 's/"name": "inner-shell"/"hidden": true, "name": "inner-shell"/' p/scene.json > p/hidden.json
  "$mvr" info p/hidden.json > hidden.log 2>&1 && grep 'inner-shell' hidden.log | grep -q 'hidden (classifies nothing)' \
    && test "$(grep -c 'hidden (classifies nothing)' hidden.log)" -eq 1 || fail "info on a hidden region: $(cat hidden.log)"
  head -c 32 /dev/zero > v.raw && printf '{"size": [2, 2, 2], "dims": 1, "dtype": "float32"}' > v.raw.json
  "$mvr" info v.raw.json > raw.log 2>&1 && grep -q 'describes the raw volume' raw.log \
    && grep -q '2 x 2 x 2 voxels' raw.log || fail "info on a raw sidecar: $(cat raw.log)"
  # A (2, 3) float32 .npy: neither an embedding nor a mask; the error says what was found.
  printf '\223NUMPY\001\000\166\000' > odd.npy
  printf "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }%58s\n" '' >> odd.npy
  head -c 24 /dev/zero >> odd.npy
  if "$mvr" info odd.npy > odd.log 2>&1; then fail "info accepted a (2, 3) array"; fi
  cat odd.log
  grep -q 'odd.npy' odd.log && grep -q 'shape' odd.log && grep -q '(2, 3) float32' odd.log || fail "odd.npy message"
  ;;
progress-log)
  "$mvr" phantom --out p --size 12 --dims 4 > /dev/null || fail "phantom"
  # stderr into a file (not a terminal): plain lines, no carriage returns, a handful per stage
  "$mvr" render --scene p/scene.json --mode full --size 24x24 --gl "$gl" --out f.png 2> render.log > /dev/null \
    || fail "render: $(cat render.log)"
  cat render.log
  ! grep -q "$cr" render.log || fail "carriage returns in a redirected render log"
  grep -q '100 %' render.log || fail "no progress in the render log"
  test "$(grep -c ' %' render.log)" -le 40 || fail "more than 40 progress lines"
  "$mvr" bench-full --phantom 8,4 --size 16x16 --rays 40 --repeat 1 --configs default --out b 2>&1 | cat > bench.log
  ! grep -q "$cr" bench.log || fail "carriage returns in a piped bench-full log"
  grep -q '100 %' bench.log || fail "no progress in the bench-full log"
  ;;
progress-terminal)
  command -v script > /dev/null || fail "needs script(1) (util-linux) to give mvr a terminal"
  "$mvr" phantom --out p --size 12 --dims 4 > /dev/null || fail "phantom"
  script -qec "'$mvr' render --scene p/scene.json --mode full --size 24x24 --gl '$gl' --out f.png" /dev/null > tty.log 2>&1 \
    || fail "render on a terminal: $(cat tty.log)"
  grep -q 'positions  *\[#\{24\}\] 100 %' tty.log || fail "no full progress bar on a terminal: $(cat -v tty.log | head -5)"
  grep -q "${cr}.*\[#*\.\.*\]" tty.log || fail "the bar is not redrawn in place"
  ;;
*) fail "unknown check $check" ;;
esac
echo "OK $check"
