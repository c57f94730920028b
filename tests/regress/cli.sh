#!/usr/bin/env bash
# CLI regressions of issue 21 (tests/regress/CMakeLists.txt): what `mvr info` / `mvr render` say
# for hostile paths, checked as a user sees them.  usage: cli.sh MVR GL WORKDIR CASE
set -uo pipefail
mvr=$1 gl=$2 work=$3 what=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
case $what in
fifo-scene) # finding 2: blocked for ever
  mkfifo s.json
  timeout 20 "$mvr" info s.json >o.log 2>&1; rc=$?
  cat o.log
  [ $rc -ne 124 ] || fail "info blocked on a FIFO"
  timeout 20 "$mvr" render --scene s.json --gl "$gl" --out a.png >r.log 2>&1; rc2=$?
  cat r.log
  [ $rc2 -ne 124 ] || fail "render blocked on a FIFO"
  grep -q "s.json.*FIFO" o.log && grep -q "s.json.*FIFO" r.log || fail "the FIFO is not named" ;;
out-first) # finding 4: --out "" and --out <folder> failed only after the frame was rendered
  "$mvr" phantom --out p --size 12 --dims 4 >/dev/null || fail phantom
  for out in "" p; do
    "$mvr" render --scene p/scene.json --mode full --size 64x64 --gl "$gl" --out "$out" >r.log 2>&1 && fail "--out '$out' succeeded"
    cat r.log
    grep -q "index:\|positions\|ms per frame\|first frame" r.log && fail "--out '$out' was checked only after rendering"
    grep -Eq "empty path|is a directory" r.log || fail "--out '$out': no reason given"
  done ;;
no-transitions) # finding 4: every material mode rendered pure background without a word
  "$mvr" phantom --out p --size 12 --dims 4 >/dev/null || fail phantom
  python3 -c "import json; s=json.load(open('p/scene.json')); del s['transfer_function']['transitions']; json.dump(s, open('p/t.json','w'))"
  "$mvr" render --scene p/t.json --mode material-nn --size 16x16 --gl "$gl" --out a.png >r.log 2>&1 || { cat r.log; fail render; }
  cat r.log
  grep -q "warning: p/t.json: every material transition" r.log || fail "no warning"
  "$mvr" render --scene p/scene.json --mode material-nn --size 16x16 --gl "$gl" --out b.png >s.log 2>&1 || fail render
  grep -q "warning" s.log && fail "a warning for a scene with transitions" ;;
*) fail "unknown case $what" ;;
esac
echo "OK: $what"
