#!/usr/bin/env bash
# Fault suite (issue 21; ctest label `fault`, tests/fault/CMakeLists.txt): kills `mvr render` with
# SIGINT, SIGTERM or SIGKILL at random points of a full-data render and right inside its index and
# PNG writes, and makes the writes fail (a full tmpfs when this machine lets us mount one, else
# RLIMIT_FSIZE); then checks that the old outputs are intact, that no temporary file is left (after
# SIGKILL: that the next run removes it), and that the next run is correct (the image byte for byte
# the uninterrupted one: the default index build is deterministic).
# usage: fault.sh MVR GL WORKDIR kill-render|kill-writes|write-failure [SIGNAL [INJECT.so]]
set -uo pipefail
mvr=$1 gl=$2 work=$3 what=$4 sig=${5:-} inject=${6:-}
fail() { echo "FAIL: $*"; exit 1; }
temps() { find "$@" -name '*.tmp[0-9]*_[0-9]*' -o -name '*.tmp-[0-9]*-[0-9]*' 2>/dev/null; }
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
"$mvr" phantom --out p --size 20 --dims 4 --seed 7 >/dev/null || fail "phantom"
render() { # render OUT CACHE [MODE SIZE]: the full-data view every run compares (or a big nn image)
  "$mvr" render --scene p/scene.json --mode "${3:-full}" --size "${4:-96x96}" --gl "$gl" --out "$1" \
    --set "full_data.index_cache=$PWD/$2"
}
start_render() { # the same in the background, $pid being mvr itself (exec'd, so signals reach it;
  # env --default-signal: a shell starts background jobs with SIGINT ignored)
  ( exec env --default-signal=INT,TERM "$mvr" render --scene p/scene.json --mode full --size 96x96 --gl "$gl" \
      --out "$1" --set "full_data.index_cache=$PWD/$2" ) >run.log 2>&1 &
  pid=$!
}
render ref.png cache-ref >ref.log 2>&1 || { cat ref.log; fail "reference render"; }
cp ref.png old.png # the "old output" every interrupted run targets
RANDOM=$$

check_after() { # what a killed run must leave, then the next run's result
  local label=$1 ref=${2:-ref.png} mode=${3:-full} size=${4:-96x96}
  cmp -s old.png "$ref" || fail "$label: the old output changed (half-written or lost)"
  if [ "$sig" != KILL ]; then
    left=$(temps . cache)
    [ -z "$left" ] || fail "$label: temporary files left after SIG$sig: $left"
  fi
  render old.png cache "$mode" "$size" >next.log 2>&1 || { cat next.log; fail "$label: the next run failed"; }
  cmp -s old.png "$ref" || fail "$label: the next run's image differs from the uninterrupted one"
  left=$(temps . cache)
  [ -z "$left" ] || fail "$label: temporary files still there after the next run: $left"
}

case $what in
kill-render) # random points of a whole run (index build, positions, compositing, PNG write)
  for i in 1 2 3 4 5 6; do
    rm -rf cache
    start_render old.png cache
    delay=$(( RANDOM % 2500 ))
    sleep "$(printf '0.%03d' $((delay % 1000)))"; [ $delay -ge 1000 ] && sleep $((delay / 1000))
    kill -"$sig" $pid 2>/dev/null
    wait $pid; rc=$?
    echo "run $i: SIG$sig after ${delay} ms, exit $rc"
    check_after "run $i (${delay} ms)"
  done ;;
kill-writes) # right inside the index write (caught by polling for its temporary file: it is
  # written in many pieces), and in the middle of the PNG write (one write(2) call: inject_signal.c
  # makes the process send itself the signal half-way through it)
  # (The save lasts milliseconds: up to 8 tries, each with a fresh cache, to catch it.)
  hit=""
  for try in 1 2 3 4 5 6 7 8; do
    rm -rf cache
    start_render old.png cache
    while kill -0 $pid 2>/dev/null; do
      hit=$(temps cache | head -1)
      [ -n "$hit" ] && break
    done
    kill -"$sig" $pid 2>/dev/null
    wait $pid; rc=$?
    [ -n "$hit" ] && break
    echo "index write: try $try ended before its temporary file was seen"
  done
  [ -n "$hit" ] || { cat run.log; fail "index: never saw its temporary file in 8 tries"; }
  echo "index write: SIG$sig while $hit existed, exit $rc"
  check_after "index write"
  [ -n "$inject" ] || fail "no inject_signal library given"
  signum=$(kill -l "$sig")
  MVR_FAULT_MATCH=".png.tmp" MVR_FAULT_SIGNAL=$signum LD_PRELOAD="$inject" render old.png cache >run.log 2>&1; rc=$?
  [ $rc -eq $((128 + signum)) ] || { cat run.log; fail "png: expected death by SIG$sig (exit $((128 + signum))), got $rc"; }
  echo "png write: SIG$sig half-way through its write(2), exit $rc"
  check_after "png write" ;;
write-failure) # a full disk (tmpfs) or, where mounting is not allowed, RLIMIT_FSIZE
  mkdir -p small
  if [ -z "${MVR_FAULT_NO_MOUNT:-}" ] && mount -t tmpfs -o size=96k tmpfs small 2>/dev/null; then
    kind="a full 96 KiB tmpfs"
    trap 'umount "$work/small" 2>/dev/null' EXIT
    cp ref.png small/old.png || fail "tmpfs too small for the old output"
    cat /dev/zero > small/filler 2>/dev/null # fill it: no room for the new PNG nor the index
    outdir=small cachedir=small/cache
    run_limited() { "$@"; }
  else
    kind="RLIMIT_FSIZE of 4 KiB (no tmpfs: mount refused, or MVR_FAULT_NO_MOUNT set)"
    cp ref.png small/old.png
    outdir=small cachedir=small/cache
    run_limited() { (trap '' XFSZ; ulimit -f 4; exec "$@"); }
  fi
  echo "write failure through $kind"
  run_limited "$mvr" render --scene p/scene.json --mode full --size 96x96 --gl "$gl" --out "$outdir/old.png" \
    --set "full_data.index_cache=$PWD/$cachedir" >wf.log 2>&1; rc=$?
  cat wf.log
  [ $rc -ne 0 ] || fail "a failed PNG write exited 0"
  grep -q "old.png" wf.log || fail "the error does not name the output"
  grep -Eq "No space left on device|File too large" wf.log || fail "the error does not give the system's reason"
  grep -q "index cache in .* is not written" wf.log || fail "the failed index save was not said"
  [ "$(grep -c 'index cache in' wf.log)" -eq 1 ] || fail "the failed index save was said more than once"
  cmp -s "$outdir/old.png" ref.png || fail "the old output changed"
  left=$(temps "$outdir")
  [ -z "$left" ] || fail "temporary files left: $left"
  # With room again (the index still does not fit: said, not fatal) the next run is correct.
  rm -f small/filler
  render "$outdir/old.png" "$cachedir" >next.log 2>&1 || { cat next.log; fail "the next run failed"; }
  cmp -s "$outdir/old.png" ref.png || fail "the next run's image differs"
  [ -z "$(temps "$outdir")" ] || fail "temporary files after the next run" ;;
*) fail "unknown case $what" ;;
esac
echo "OK: $what ${sig:+SIG$sig}"
