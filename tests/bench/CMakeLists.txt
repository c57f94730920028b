# The benchmark harness itself is `mvr bench` (render modes vs the plain 1-D TF composite, peak RSS
# per mode) and `mvr bench-full` (full-data configurations: time vs error against exact search),
# thin commands around src/bench (its unit tests: tests/unit/bench). These smoke tests run both on a
# tiny phantom and check that the table, CSV and plot are written; the numbers themselves are never
# asserted (performance is shown by the harness, not by timed tests).
# The plots are drawn by `mvr-plot` of the datasets-scripts venv (cmake/setup-venv.sh), handed to
# mvr through MVR_PLOT; a missing venv fails those tests (as it fails datasets_pytest).
if(NOT TARGET mvr)
  return()
endif()
set(out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
# The venv's bin folder: beside MVR_VENV_PYTHON when it is set (datasets-scripts/CMakeLists.txt,
# configured after this folder), else where that file's default puts it.
if(MVR_VENV_PYTHON)
  get_filename_component(_venv_bin "${MVR_VENV_PYTHON}" DIRECTORY)
else()
  set(_venv_bin "${PROJECT_SOURCE_DIR}/datasets-scripts/.venv/bin")
endif()
set(mvr_plot "${_venv_bin}/mvr-plot")
set(check_png "sh '${CMAKE_CURRENT_SOURCE_DIR}/check_png.sh'")
# mvr bench-index: a row per phantom and round in the CSV, the medians' table; a bad --sides is
# refused before anything runs (no CSV).
add_test(NAME bench.smoke.index
         COMMAND sh -c "rm -rf '${out}/index' && mkdir -p '${out}' && '$<TARGET_FILE:mvr>' bench-index --sides 8,10 --dims 4 --repeat 2 --set full_data.ef_construction=40 --out '${out}/index' > '${out}/index.log' 2>&1; rc=$?; cat '${out}/index.log'; test $rc -eq 0 && test $(wc -l < '${out}/index/bench_index.csv') -eq 5 && grep -q '^10,4,2,1000,' '${out}/index/bench_index.csv' && grep -q '^ *10³ × *4 ' '${out}/index.log' || exit 1; if '$<TARGET_FILE:mvr>' bench-index --sides 8,x --out '${out}/index-bad' > '${out}/index-bad.log' 2>&1; then exit 1; fi; cat '${out}/index-bad.log'; grep -q -- '--sides' '${out}/index-bad.log' && test ! -e '${out}/index-bad/bench_index.csv'")
add_test(NAME bench.smoke.modes
         COMMAND sh -c "rm -rf '${out}/modes' && mkdir -p '${out}' && '$<TARGET_FILE:mvr>' bench --phantom 16,4 --sizes 32x32 --runs 1 --warmup 0 --ess both --out '${out}/modes' > '${out}/modes.log' 2>&1; rc=$?; cat '${out}/modes.log'; test $rc -eq 0 && test -s '${out}/modes/bench.csv' && grep -q '^32x32,embedded,on,' '${out}/modes/bench.csv' && head -1 '${out}/modes/bench.csv' | grep -q ',peak_rss_bytes,volume_bytes,rss_to_volume,gl_renderer,index_bytes,gpu_table_bytes,cpu_table_bytes,budget_bytes,rss_to_budget$' && grep -q '^wrote ${out}/modes/bench.png$' '${out}/modes.log' && ${check_png} '${out}/modes/bench.png' 600 400 20000")
add_test(NAME bench.smoke.full
         COMMAND sh -c "rm -rf '${out}/full' && mkdir -p '${out}' && '$<TARGET_FILE:mvr>' bench-full --phantom 8,4 --size 16x16 --rays 40 --repeat 1 --configs reference,default --frame-configs reference,default --frame-repeat 2 --out '${out}/full' > '${out}/full.log' 2>&1; rc=$?; cat '${out}/full.log'; test $rc -eq 0 && test -s '${out}/full/bench_full.csv' && grep -q '^\"reference\",' '${out}/full/bench_full.csv' && head -1 '${out}/full/bench_full.csv' | grep -q ',index,index_build_s,index_load_s$' && grep -q '^\"default\",[0-9.e-]*,[0-9.e+-]*,2,' '${out}/full/bench_full_frames.csv' && grep -q '^wrote ${out}/full/bench_full.png$' '${out}/full.log' && ${check_png} '${out}/full/bench_full.png' 800 500 20000")
set_property(TEST bench.smoke.modes bench.smoke.full APPEND PROPERTY ENVIRONMENT "MVR_PLOT=${mvr_plot}")
# Without mvr-plot (MVR_PLOT names no file, PATH has none; then an mvr-plot that fails) the CSVs are
# still written, the exit code is 0, one line says why there is no plot and gives the command that
# draws it, and no figure of an earlier run is left beside the new CSVs.
add_test(NAME bench.smoke.no-plot
         COMMAND sh -c "rm -rf '${out}/noplot' && mkdir -p '${out}/noplot/b' && echo old > '${out}/noplot/b/bench.png' && MVR_PLOT='${out}/noplot/none/mvr-plot' PATH=/usr/bin:/bin '$<TARGET_FILE:mvr>' bench --phantom 12,4 --modes nn --sizes 16x16 --runs 1 --warmup 0 --ess both --out '${out}/noplot/b' > '${out}/noplot/b.log' 2>&1 || exit 1; cat '${out}/noplot/b.log'; test -s '${out}/noplot/b/bench.csv' && test -s '${out}/noplot/b/ess_speedup.csv' && test ! -e '${out}/noplot/b/bench.png' && grep -qx 'no plot: MVR_PLOT=${out}/noplot/none/mvr-plot is not an executable file and mvr-plot not found on PATH (install datasets-scripts, or set MVR_PLOT); draw it with: mvr-plot bench ${out}/noplot/b/bench.csv -o ${out}/noplot/b/bench.png' '${out}/noplot/b.log' || exit 1; MVR_PLOT=/bin/false PATH=/usr/bin:/bin '$<TARGET_FILE:mvr>' bench-full --phantom 8,4 --size 16x16 --rays 10 --repeat 1 --configs default --out '${out}/noplot/f' > '${out}/noplot/f.log' 2>&1 || exit 1; cat '${out}/noplot/f.log'; test -s '${out}/noplot/f/bench_full.csv' && test ! -e '${out}/noplot/f/bench_full.png' && test $(grep -c '^no plot: ' '${out}/noplot/f.log') -eq 1 && grep -qx 'no plot: /bin/false failed with exit status 1; draw it with: mvr-plot full ${out}/noplot/f/bench_full.csv -o ${out}/noplot/f/bench_full.png' '${out}/noplot/f.log'")
# --serial-builds: two runs build byte-identical graph indexes and measure the same errors (at this
# size two threaded builds already differ, so the test fails if the option builds threaded).
set(errcol "awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i==\"region_error\") c=i} NR==2{print $c}'")
add_test(NAME bench.smoke.full-serial
         COMMAND sh -c "rm -rf '${out}/serial-a' '${out}/serial-b' && for d in serial-a serial-b; do '$<TARGET_FILE:mvr>' bench-full --phantom 24,4 --size 24x24 --rays 60 --repeat 1 --configs 'S ef8' --serial-builds --out '${out}/'$d || exit 1; done && for f in '${out}'/serial-a/index-cache-serial/hnsw-*.mvrann; do cmp \"$f\" '${out}'/serial-b/index-cache-serial/$(basename \"$f\") || exit 1; done && a=$(${errcol} '${out}/serial-a/bench_full.csv') && b=$(${errcol} '${out}/serial-b/bench_full.csv') && echo \"region error $a / $b\" && test -n \"$a\" && test \"$a\" = \"$b\"")
# A full-data mode's runs are new views' frames, never a cached view's re-composite (0.001 ms on
# the old code; a new 12³ view's positions take milliseconds): its fastest run is above 0.1 ms.
add_test(NAME bench.smoke.modes-full
         COMMAND sh -c "rm -rf '${out}/modes-full' && '$<TARGET_FILE:mvr>' bench --phantom 12,4 --modes full,nn --sizes 32x32 --runs 3 --warmup 0 --ess on --out '${out}/modes-full' && awk -F, '$2==\"full\" { if ($5 + 0 < 0.1) { print \"full min_ms \" $5; bad = 1 } n++ } END { exit bad || n != 1 }' '${out}/modes-full/bench.csv'")
# Bad options fail before anything is measured, with a message naming the option, and leave no CSV.
add_test(NAME bench.smoke.full-bad-frame-configs
         COMMAND sh -c "rm -rf '${out}/badfc' && mkdir -p '${out}' && for fc in , bogus; do if '$<TARGET_FILE:mvr>' bench-full --phantom 8,4 --size 16x16 --rays 10 --repeat 1 --configs default --frame-configs $fc --out '${out}/badfc' > '${out}/badfc.log' 2>&1; then echo \"--frame-configs $fc was accepted\"; exit 1; fi; grep -q -- '--frame-configs' '${out}/badfc.log' || exit 1; if grep -q 'exact 2-NN' '${out}/badfc.log'; then echo \"--frame-configs $fc was checked after the measurement\"; exit 1; fi; test ! -e '${out}/badfc/bench_full.csv' || exit 1; done")
# A CSV that cannot be written is an error, not a 'wrote' line (the target is a folder here).
add_test(NAME bench.smoke.full-unwritable-csv
         COMMAND sh -c "rm -rf '${out}/nocsv' && mkdir -p '${out}/nocsv/bench_full.csv' && if '$<TARGET_FILE:mvr>' bench-full --phantom 8,4 --size 16x16 --rays 10 --repeat 1 --configs default --out '${out}/nocsv'; then exit 1; fi")
# Modes without empty-space skipping (mip, full) are measured once with --ess both: one row with
# ess n/a each (not an "on" and an "off" row of the same pass), and speed-up n/a.
add_test(NAME bench.smoke.ess-na
         COMMAND sh -c "rm -rf '${out}/essna' && '$<TARGET_FILE:mvr>' bench --phantom 12,4 --modes nn,mip,full --sizes 16x16 --runs 1 --warmup 0 --ess both --out '${out}/essna' > /dev/null && cat '${out}/essna/bench.csv' '${out}/essna/ess_speedup.csv' && awk -F, '$2==\"mip\" || $2==\"full\" { if ($3 != \"n/a\") bad = 1; n++ } $2==\"nn\" { nn[$3]++ } END { exit bad || n != 2 || nn[\"on\"] != 1 || nn[\"off\"] != 1 }' '${out}/essna/bench.csv' && grep -q '^16x16,mip,n/a$' '${out}/essna/ess_speedup.csv' && grep -q '^16x16,full,n/a$' '${out}/essna/ess_speedup.csv'")
# ess_speedup.csv that cannot be written is an error (the target is a folder here), not a 'wrote'
# line with exit 0; no temporary file is left behind.
add_test(NAME bench.smoke.unwritable-ess-csv
         COMMAND sh -c "rm -rf '${out}/noess' && mkdir -p '${out}/noess/ess_speedup.csv' && if '$<TARGET_FILE:mvr>' bench --phantom 12,4 --modes nn --sizes 16x16 --runs 1 --warmup 0 --ess both --out '${out}/noess' 2> '${out}/noess.log'; then exit 1; fi; cat '${out}/noess.log'; grep -q 'ess_speedup.csv' '${out}/noess.log' && ls '${out}/noess'; test -z \"$(ls '${out}/noess' | grep tmp)\"")
# Without --ess both, an earlier run's ess_speedup.csv is removed (it would pass for this run's).
add_test(NAME bench.smoke.stale-ess-csv
         COMMAND sh -c "rm -rf '${out}/stale' && mkdir -p '${out}/stale' && echo 'size,mode,speedup' > '${out}/stale/ess_speedup.csv' && '$<TARGET_FILE:mvr>' bench --phantom 12,4 --modes nn --sizes 16x16 --runs 1 --warmup 0 --ess on --out '${out}/stale' > /dev/null && test -s '${out}/stale/bench.csv' && test ! -e '${out}/stale/ess_speedup.csv'")
# A full-data mode reports its progress (index build, positions) on stderr, also into a log.
add_test(NAME bench.smoke.full-progress
         COMMAND sh -c "rm -rf '${out}/progress' && mkdir -p '${out}/progress' && '$<TARGET_FILE:mvr>' bench --phantom 12,4 --modes full --sizes 16x16 --runs 1 --warmup 0 --ess on --out '${out}/progress/b' > /dev/null 2> '${out}/progress/err.log'; rc=$?; cat '${out}/progress/err.log'; test $rc -eq 0 && grep -q '^\\[16x16 full\\] positions *100 %' '${out}/progress/err.log'")
set_tests_properties(bench.smoke.modes bench.smoke.modes-full bench.smoke.full bench.smoke.no-plot bench.smoke.full-serial bench.smoke.full-bad-frame-configs
                     bench.smoke.full-unwritable-csv bench.smoke.ess-na bench.smoke.unwritable-ess-csv bench.smoke.stale-ess-csv
                     bench.smoke.full-progress PROPERTIES LABELS bench TIMEOUT 300)
set_property(TEST bench.smoke.ess-na APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache)
set_property(TEST bench.smoke.full-progress APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache-progress)
set_property(TEST bench.smoke.full APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache)
set_property(TEST bench.smoke.no-plot APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache-noplot)
set_property(TEST bench.smoke.modes-full APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache)
set_property(TEST bench.smoke.full-serial APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache)
