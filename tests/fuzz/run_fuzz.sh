#!/usr/bin/env bash
# One fuzz target under ctest (CMakeLists.txt): runs BIN for SECONDS on a scratch copy of
# corpus/NAME (the committed corpus is never changed) with dict/NAME.dict, ASan + UBSan +
# LeakSanitizer (a leak fails the run; lsan.supp names the third-party leaks allowed and why).
# Fails on a crash, a leak, a timeout, an out-of-memory or an escaped exception; the input is left
# in BUILD/artifacts/NAME/ and the replay command printed. Prints the figures of the run.
# usage: run_fuzz.sh BIN NAME SRC_DIR BUILD_DIR SECONDS
set -uo pipefail
bin=$1 name=$2 src=$3 build=$4 secs=$5
work="$build/runs/$name" # the run's scratch corpus and log
art="$build/artifacts/$name"
rm -rf "$work"
mkdir -p "$work/corpus" "$art"
if ! ls "$src/corpus/$name"/* >/dev/null 2>&1; then
  echo "run_fuzz: no committed corpus in $src/corpus/$name"
  exit 1
fi
cp "$src/corpus/$name"/* "$work/corpus/"
seeds=$(ls "$work/corpus" | wc -l)
dict=()
[ -f "$src/dict/$name.dict" ] && dict=("-dict=$src/dict/$name.dict")
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$src/lsan.supp:print_suppressions=1:fast_unwind_on_malloc=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
"$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1536 -max_len=65536 \
  -print_final_stats=1 -artifact_prefix="$art/" "${dict[@]}" "$work/corpus" >"$work/log" 2>&1
rc=$?
# The figures: executions, speed, coverage at the start (the seeds) and at the end, corpus size.
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$')
speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$work/log" | grep -o '[0-9]*$')
cov0=$(grep -m1 'INITED' "$work/log" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*')
cov1=$(grep -E '^#[0-9]+' "$work/log" | grep -o 'cov: [0-9]*' | tail -1 | grep -o '[0-9]*')
final=$(ls "$work/corpus" | wc -l)
echo "fuzz $name: ${secs} s, ${execs:-?} executions, ${speed:-?} exec/s, coverage ${cov0:-?} -> ${cov1:-${cov0:-?}} edges, corpus $seeds -> $final files, exit $rc"
grep -E 'Suppressions used|^ *[0-9]+ +[0-9]+ +leak:' "$work/log" | head -20
if [ $rc -ne 0 ]; then
  echo "---- last 80 lines of $work/log ----"
  tail -80 "$work/log"
  for f in "$art"/*; do
    [ -f "$f" ] && echo "input kept: $f  (replay: ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$src/lsan.supp $bin $f)"
  done
fi
exit $rc
