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
         COMMAND sh -c "rm -rf '${out}/full' && '${mvr}' phantom --out '${out}/full' --size 12 --dims 4 --seed 1 >/dev/null && '${mvr}' render --scene '${out}/full/scene.json' --mode full --size 32x32 --repeat 3 --gl osmesa --out '${out}/full/f.png' > '${out}/full.log' && cat '${out}/full.log' && grep -q 'first frame [0-9.]* ms (positions [0-9.]* ms, composite [0-9.]* ms); 2 repeats of the same view reuse the cache' '${out}/full.log' && test -s '${out}/full/f.png'")
# A number no double holds is a syntax error naming the scene file (exit 2, not an uncaught json exception).
add_test(NAME cli.scene.number-overflow
         COMMAND sh -c "mkdir -p '${out}' && printf '{\"mvr_scene\": 1, \"volume\": {\"file\": \"v.nrrd\"}, \"embedding\": {\"file\": \"e.npy\"}, \"settings\": {\"step_size\": 1e400}}' > '${out}/big.json' && '${mvr}' info '${out}/big.json' > '${out}/big.log' 2>&1; rc=$?; cat '${out}/big.log'; test $rc -eq 2 && grep -q 'big.json' '${out}/big.log'")
# --phantom N[,D] takes whole numbers only.
add_test(NAME cli.phantom.whole-numbers
         COMMAND sh -c "if '${mvr}' bench-full --phantom 16abc,4 --size 8x8 --rays 1 --configs default --out '${out}/ph' > '${out}/ph.log' 2>&1; then exit 1; fi; cat '${out}/ph.log'; grep -q -- '--phantom' '${out}/ph.log'")
set_tests_properties(cli.render.full-first-frame cli.scene.number-overflow cli.phantom.whole-numbers PROPERTIES
                     LABELS cli TIMEOUT 120)
set_property(TEST cli.render.full-first-frame APPEND PROPERTY ENVIRONMENT XDG_CACHE_HOME=${out}/cache)
