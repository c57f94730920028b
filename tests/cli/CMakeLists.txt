# The CLI's own behaviour (what it prints, how it fails), on tiny inputs. Renders and benchmarks
# have their own suites (tests/render, tests/bench); these check the command-line contract.
if(NOT TARGET mvr)
  return()
endif()
set(out ${CMAKE_CURRENT_BINARY_DIR}/work)
set(mvr "$<TARGET_FILE:mvr>")
# Full-data modes: the first frame computes the positions, the repeats find them cached;
# both are printed, and the first frame is not the (near-zero) composite time alone.
add_test(NAME cli.render.full-first-frame
         COMMAND sh -c "rm -rf '${out}/full' && '${mvr}' phantom --out '${out}/full' --size 12 --dims 4 --seed 1 >/dev/null && '${mvr}' render --scene '${out}/full/scene.json' --mode full --size 32x32 --repeat 3 --gl ${MVR_TEST_GL_BACKEND} --out '${out}/full/f.png' > '${out}/full.log' && cat '${out}/full.log' && grep -q 'first frame [0-9.]* ms (positions [0-9.]* ms, composite [0-9.]* ms); 2 repeats of the same view reuse the cache' '${out}/full.log' && test -s '${out}/full/f.png'")
# A number no double holds is a syntax error naming the scene file (exit 2, not an uncaught json exception).
add_test(NAME cli.scene.number-overflow
         COMMAND sh -c "mkdir -p '${out}' && printf '{\"mvr_scene\": 1, \"volume\": {\"file\": \"v.nrrd\"}, \"embedding\": {\"file\": \"e.npy\"}, \"settings\": {\"step_size\": 1e400}}' > '${out}/big.json' && '${mvr}' info '${out}/big.json' > '${out}/big.log' 2>&1; rc=$?; cat '${out}/big.log'; test $rc -eq 2 && grep -q 'big.json' '${out}/big.log'")
# --phantom N[,D] takes whole numbers only.
add_test(NAME cli.phantom.whole-numbers
         COMMAND sh -c "mkdir -p '${out}' && if '${mvr}' bench-full --phantom 16abc,4 --size 8x8 --rays 1 --configs default --out '${out}/ph' > '${out}/ph.log' 2>&1; then exit 1; fi; cat '${out}/ph.log'; grep -q -- '--phantom' '${out}/ph.log'")
# Basic modes: the first (cold) frame is reported apart, time and prepare; "ms per frame" is the
# median of frames 2..N (the old line gave the median of all N and the last frame's prepare).
add_test(NAME cli.render.repeat-first-frame
         COMMAND sh -c "rm -rf '${out}/rep' && mkdir -p '${out}/rep' && '${mvr}' phantom --out '${out}/rep' --size 16 --dims 4 >/dev/null && '${mvr}' render --scene '${out}/rep/scene.json' --mode nn --size 16x16 --repeat 3 --gl ${MVR_TEST_GL_BACKEND} --out '${out}/rep/a.png' > '${out}/rep/3.log' && '${mvr}' render --scene '${out}/rep/scene.json' --mode nn --size 16x16 --gl ${MVR_TEST_GL_BACKEND} --out '${out}/rep/b.png' > '${out}/rep/1.log' && cat '${out}/rep/3.log' '${out}/rep/1.log' && grep -q ': [0-9.]* ms per frame (median of frames 2..3; prepare [0-9.]* ms); first frame [0-9.]* ms (prepare [0-9.]* ms)' '${out}/rep/3.log' && grep -q ': [0-9.]* ms per frame (the first frame; prepare [0-9.]* ms)' '${out}/rep/1.log'")
# Options are checked before the scene is loaded or the phantom generated: the error names the
# option (here the scene file does not even exist), and --sizes is called --sizes.
add_test(NAME cli.options.checked-first
         COMMAND sh -c "mkdir -p '${out}/opt' && cd '${out}/opt' && \
           if '${mvr}' render --scene missing.json --gl bogus --out a.png > gl.log 2>&1; then exit 1; fi; cat gl.log; grep -q -- '--gl' gl.log || exit 1; \
           if '${mvr}' render --scene missing.json --size 0x16 --out a.png > size.log 2>&1; then exit 1; fi; cat size.log; grep -q -- '--size' size.log || exit 1; \
           if '${mvr}' bench --phantom 16,4 --gl bogus --out b > bgl.log 2>&1; then exit 1; fi; cat bgl.log; grep -q -- '--gl' bgl.log && ! grep -q 'generating the phantom' bgl.log || exit 1; \
           if '${mvr}' bench --phantom 16,4 --sizes 16x16,0x16 --out b > bsz.log 2>&1; then exit 1; fi; cat bsz.log; grep -q -- '--sizes' bsz.log && ! grep -q 'generating the phantom' bsz.log || exit 1; \
           test ! -e b")
# Duplicate --sizes / --modes entries are errors (they were measured and written twice).
add_test(NAME cli.bench.duplicates
         COMMAND sh -c "rm -rf '${out}/dup' && mkdir -p '${out}/dup' && cd '${out}/dup' && \
           if '${mvr}' bench --phantom 16,4 --sizes 16x16,16x16 --runs 1 --warmup 0 --out b > s.log 2>&1; then exit 1; fi; cat s.log; grep -q -- '--sizes.*twice' s.log || exit 1; \
           if '${mvr}' bench --phantom 16,4 --modes nn,mip,nn --sizes 16x16 --runs 1 --warmup 0 --out b > m.log 2>&1; then exit 1; fi; cat m.log; grep -q -- '--modes.*twice' m.log || exit 1; \
           test ! -e b/bench.csv")
# A phantom too large to hold fails up front naming the options and the byte count (1024³·64·4
# bytes), not with a bare std::bad_alloc; also through `bench --phantom`.
add_test(NAME cli.phantom.too-large
         COMMAND sh -c "mkdir -p '${out}/big' && cd '${out}/big' && \
           if '${mvr}' phantom --out p --size 1024 --dims 64 > p.log 2>&1; then exit 1; fi; cat p.log; grep -q -- '--size/--dims.*274877906944 bytes' p.log && ! grep -q bad_alloc p.log || exit 1; \
           if '${mvr}' bench --phantom 1024,64 --out b > b.log 2>&1; then exit 1; fi; cat b.log; grep -q -- '--phantom.*274877906944 bytes' b.log && ! grep -q bad_alloc b.log || exit 1; \
           test ! -e p/scene.json")
# --seed past 2^64 - 1 is an error, not clamped to 18446744073709551615; the largest value is fine.
add_test(NAME cli.phantom.seed-range
         COMMAND sh -c "rm -rf '${out}/seed' && mkdir -p '${out}/seed' && cd '${out}/seed' && \
           if '${mvr}' phantom --out p --size 8 --dims 2 --seed 99999999999999999999 > bad.log 2>&1; then exit 1; fi; cat bad.log; grep -q -- '--seed' bad.log && test ! -e p/scene.json || exit 1; \
           '${mvr}' phantom --out q --size 8 --dims 2 --seed 18446744073709551615 > ok.log && grep -q 's18446744073709551615' ok.log")
# --set key=value: a bad key or value fails before the scene is loaded (it does not exist here),
# naming the key; a good one changes the image exactly as the same setting in the scene does.
add_test(NAME cli.render.set
         COMMAND sh -c "rm -rf '${out}/set' && mkdir -p '${out}/set' && cd '${out}/set' && \
           if '${mvr}' render --scene missing.json --set step_size=9 --out a.png > bad.log 2>&1; then exit 1; fi; cat bad.log; grep -q 'settings.step_size' bad.log && ! grep -q missing.json bad.log || exit 1; \
           if '${mvr}' render --scene missing.json --set stepsize=0.5 --out a.png > key.log 2>&1; then exit 1; fi; cat key.log; grep -q 'step_size' key.log || exit 1; \
           '${mvr}' phantom --out p --size 12 --dims 4 >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode preclass --size 24x24 --out base.png >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode preclass --set step_size=2 --size 24x24 --out set.png >/dev/null && \
           sed -e 's/\"step_size\": *[0-9.e+-]*/\"step_size\": 2/' p/scene.json > p/edited.json && \
           grep -q '\"step_size\": 2' p/edited.json && \
           '${mvr}' render --scene p/edited.json --mode preclass --size 24x24 --out edited.png >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode preclass --set background=1,1,1,1 --size 24x24 --out white.png >/dev/null && \
           ! cmp -s base.png set.png && cmp set.png edited.png && ! cmp -s base.png white.png")
# show_bbox / show_axes: `mvr render` draws the view overlay's lines over its image (their pixels are
# checked in tests/unit/render/ViewOverlayTest.cpp and tests/ui/View3dTest.cpp); off, the image is the plain one.
add_test(NAME cli.render.overlay
         COMMAND sh -c "rm -rf '${out}/overlay' && mkdir -p '${out}/overlay' && cd '${out}/overlay' && \
           '${mvr}' phantom --out p --size 12 --dims 4 >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode nn --size 96x96 --out base.png >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode nn --size 96x96 --set show_bbox=true --out box.png >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode nn --size 96x96 --set show_axes=true --out axes.png >/dev/null && \
           '${mvr}' render --scene p/scene.json --mode nn --size 96x96 --set show_bbox=false --set show_axes=false --out off.png >/dev/null && \
           ! cmp -s base.png box.png && ! cmp -s base.png axes.png && ! cmp -s box.png axes.png && cmp base.png off.png")
# bench-surface: both surface modes measured on a small phantom, material-surfacenets closer to the
# sphere than material-mc (its ratio line prints > 1 for both measures).
add_test(NAME cli.bench-surface.runs
         COMMAND sh -c "mkdir -p '${out}' && '${mvr}' bench-surface --size 24 --width 48 --height 48 --runs 1 > '${out}/bs.txt' && cat '${out}/bs.txt' && \
           grep -q '^material-mc  ' '${out}/bs.txt' && grep -q '^material-surfacenets  ' '${out}/bs.txt' && grep -q 'GPU textures' '${out}/bs.txt' && \
           grep -Eq 'distance [1-9][0-9.]*×, normal angle [1-9][0-9.]*×' '${out}/bs.txt'")
# The schema and the mode table as a person reads them, and as the docs' Markdown tables.
add_test(NAME cli.settings.lists
         COMMAND sh -c "'${mvr}' settings | grep -q 'full_data.ef  *10  *\\[1, 4096\\]' && '${mvr}' modes | grep -q '^material-mc  *two-step' && '${mvr}' settings --markdown | grep -q '^| .step_size. | number | 0.5 |' && '${mvr}' settings --json | grep -q '\"modes\"'")
# --gl offers the backends this build has (MVR_GL_BACKENDS): its help lists them, and a typo or a
# backend the build lacks fails naming them, before the scene is loaded.
string(JOIN ", " gl_names ${MVR_GL_BACKENDS})
string(JOIN "|" gl_bar ${MVR_GL_BACKENDS})
set(gl_missing_checks "")
foreach(b egl osmesa)
  if(NOT b IN_LIST MVR_GL_BACKENDS)
    string(APPEND gl_missing_checks "if '${mvr}' render --scene missing.json --gl ${b} --out a.png > ${b}.log 2>&1; then exit 1; fi; cat ${b}.log; grep -q -- '--gl.*no ${b} GL backend.*it has: ${gl_names}' ${b}.log || exit 1; ")
  endif()
endforeach()
add_test(NAME cli.options.gl-backends
         COMMAND sh -c "rm -rf '${out}/gl' && mkdir -p '${out}/gl' && cd '${out}/gl' && \
           '${mvr}' render --help > help.log && grep -q -- '--gl.*GL backend ${gl_bar} (the ones this build has' help.log || exit 1; \
           if '${mvr}' render --scene missing.json --gl bogus --out a.png > bogus.log 2>&1; then exit 1; fi; cat bogus.log; grep -q 'this build has: ${gl_names})' bogus.log || exit 1; \
           ${gl_missing_checks}test ! -e a.png")
set_tests_properties(cli.render.full-first-frame cli.scene.number-overflow cli.phantom.whole-numbers
                     cli.render.repeat-first-frame cli.options.checked-first cli.bench.duplicates cli.phantom.too-large
                     cli.phantom.seed-range cli.options.gl-backends cli.render.set cli.settings.lists cli.bench-surface.runs PROPERTIES LABELS cli TIMEOUT 120)
set_property(TEST cli.render.full-first-frame APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache)
# A region of interest and a reduction factor from the command line: the render works on the part,
# a box outside the volume names volume.region.max, a malformed --roi names --roi.
add_test(NAME cli.render.roi
         COMMAND sh -c "rm -rf '${out}/roi' && '${mvr}' phantom --out '${out}/roi' --size 16 --dims 4 >/dev/null && cd '${out}/roi' && \
           '${mvr}' render --scene scene.json --roi 0:8,:,4: --downsample 2 --size 32x32 --gl ${MVR_TEST_GL_BACKEND} --out r.png > r.log 2>&1 || { cat r.log; exit 1; }; cat r.log; grep -q 'framed to the region' r.log && test -s r.png || exit 1; \
           if '${mvr}' render --scene scene.json --roi 0:99,:,: --out x.png > x.log 2>&1; then exit 1; fi; cat x.log; grep -q 'volume.region.max' x.log || exit 1; \
           if '${mvr}' render --scene scene.json --roi 0:4 --out y.png > y.log 2>&1; then exit 1; fi; cat y.log; grep -q -- '--roi' y.log && test ! -e x.png && test ! -e y.png")
set_tests_properties(cli.render.roi PROPERTIES LABELS cli TIMEOUT 120)
# Camera options of render, info on every file kind, progress on a terminal and in a log.
foreach(check view info progress-log progress-terminal)
  add_test(NAME cli.${check}
           COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/views_info_progress.sh" ${check} "${mvr}" "${out}"
                   ${MVR_TEST_GL_BACKEND} "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.${check} PROPERTIES LABELS cli TIMEOUT 300 ENVIRONMENT "XDG_CACHE_HOME=${out}/cache-${check}")
endforeach()
# A bad --set names the option once, the part of the assignment that is wrong and what was expected
# (it said "--set: --set: field '--set foo'").
add_test(NAME cli.set.message-names-once
         COMMAND sh -c "rm -rf '${out}/set' && mkdir -p '${out}/set' && cd '${out}/set' && '${mvr}' phantom --out p --size 6 --dims 2 >/dev/null && \
           for a in foo=1 mode step_size=-1; do if '${mvr}' render --scene p/scene.json --set \"\$a\" --out a.png > \"\$a.log\" 2>&1; then exit 1; fi; cat \"\$a.log\"; test \$(grep -o -- '--set:' \"\$a.log\" | wc -l) -eq 1 || exit 1; done; \
           grep -q \"field 'key': expected a setting key\" foo=1.log && grep -q \"field 'assignment': expected key=value, found mode\" mode.log && grep -q \"field 'settings.step_size'\" step_size=-1.log && test ! -e a.png")
