# Image regression of the renderer: one CTest test per case file per GL backend this build has
# (MVR_GL_BACKENDS; label `render`).
# Cases are data (cases/*.json, format in README.md); adding a file and re-running CMake — or
# just the build, thanks to CONFIGURE_DEPENDS — adds its tests.
if(NOT TARGET mvr_render)
  return()
endif()

add_executable(mvr_render_regress RenderRegression.cpp RegressionCase.cpp Tolerance.cpp ImageCompare.cpp)
target_link_libraries(mvr_render_regress PRIVATE mvr::render CLI11::CLI11)
mvr_warnings(mvr_render_regress)

set(MVR_RENDER_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(GLOB MVR_RENDER_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.json)
foreach(case IN LISTS MVR_RENDER_CASES)
  get_filename_component(name ${case} NAME_WLE)
  foreach(backend IN LISTS MVR_GL_BACKENDS)
    add_test(NAME render.${name}.${backend}
             COMMAND mvr_render_regress --case ${case} --backend ${backend} --out ${MVR_RENDER_OUT}/${backend}
                     --bitstable ${CMAKE_CURRENT_SOURCE_DIR}/bitstable.json)
    set_tests_properties(render.${name}.${backend} PROPERTIES LABELS render TIMEOUT 120)
  endforeach()
endforeach()

# --- The harness itself ------------------------------------------------------------------------
# Unit tests of the comparison and the pass rule (render.harness.unit.*), then end-to-end
# self-tests of the tool (render.harness.<what>). Every end-to-end test runs through
# selftest/RunSteps.cmake, which checks the exit code as well as the output and the files left
# (PASS_REGULAR_EXPRESSION alone would accept a harness that prints FAIL but exits 0). References
# of selftest/harness.json are made in the build folder by --update and then altered by
# mvr_render_selftest_png, so they follow the renderer (the changed-reference test alters a real
# case's current reference the same way).
add_executable(mvr_render_harness_tests selftest/ImageCompareTest.cpp ImageCompare.cpp Tolerance.cpp)
target_include_directories(mvr_render_harness_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mvr_render_harness_tests PRIVATE mvr::core GTest::gtest_main)
mvr_warnings(mvr_render_harness_tests)
gtest_discover_tests(mvr_render_harness_tests TEST_PREFIX render.harness.unit. DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS render TIMEOUT 60)

add_executable(mvr_render_selftest_png selftest/PngTool.cpp)
target_link_libraries(mvr_render_selftest_png PRIVATE mvr::core)
mvr_warnings(mvr_render_selftest_png)

set(ST ${CMAKE_CURRENT_SOURCE_DIR}/selftest)
set(H $<TARGET_FILE:mvr_render_regress>)
set(PNG $<TARGET_FILE:mvr_render_selftest_png>)
# render.harness.<name>: cmake -P RunSteps.cmake with the given -D arguments (steps, see there).
function(mvr_harness_selftest name)
  add_test(NAME render.harness.${name} COMMAND ${CMAKE_COMMAND} ${ARGN} -P ${ST}/RunSteps.cmake)
  set_tests_properties(render.harness.${name} PROPERTIES LABELS render TIMEOUT 120)
endfunction()

# Work folder W of each test; HARNESS runs selftest/harness.json (32x32, two variants, the
# "boundary" preset: at most 10 of 1024 pixels over 2/255); BASE makes W/base/harness.png from the
# current rendering (out of W/out, so it leaves no failure image there).
macro(harness_paths name)
  set(W ${CMAKE_CURRENT_BINARY_DIR}/selftest/${name})
  set(HARNESS "${H}|--case|${ST}/harness.json|--backend|${MVR_TEST_GL_BACKEND}|--tolerances|${ST}/tolerances.json")
  set(BASE "${HARNESS}|--refs|${W}/base|--out|${W}/base-out|--update")
endmacro()

# A missing reference fails with exit code 1 (not a skip) and prints the update command with this
# run's --refs and --tolerances.
harness_paths(missing-reference)
mvr_harness_selftest(missing-reference -DCLEAN=${W}
  "-DSTEP1=${H}|--case|${ST}/missing-reference.json|--backend|${MVR_TEST_GL_BACKEND}|--refs|${W}/no-refs|--tolerances|${CMAKE_CURRENT_SOURCE_DIR}/tolerances.json|--out|${W}/out"
  -DRC1=1
  "-DMATCH1=FAIL missing-reference: no reference image .*create it with: mvr_render_regress --case .*missing-reference.json --backend ${MVR_TEST_GL_BACKEND} --out .* --refs .*/no-refs --tolerances .*/tolerances.json --update"
  -DEXISTS1=${W}/out/missing-reference.rendered.png)

# A changed image is caught: a real case against its own reference with 300 of its 16384 pixels
# changed by 40 levels (made here from the current reference, so it follows the renderer) must
# fail, say so with exactly those 300 pixels, and write the three failure images.
harness_paths(changed-reference)
set(changed_case mip-p32-d4-axis-x)
mvr_harness_selftest(changed-reference -DCLEAN=${W}
  "-DSTEP1=${PNG}|alter|${CMAKE_CURRENT_SOURCE_DIR}/refs/${changed_case}.png|${W}/refs/${changed_case}.png|300|0|40"
  "-DSTEP2=${H}|--case|${CMAKE_CURRENT_SOURCE_DIR}/cases/${changed_case}.json|--backend|${MVR_TEST_GL_BACKEND}|--refs|${W}/refs|--out|${W}/out"
  -DRC2=1
  "-DMATCH2=FAIL ${changed_case}: differs from .*/refs/${changed_case}.png: [0-9.]+% of pixels over 2/255 .300 px.*if the change is intended: .*--refs .*/refs --update"
  "-DEXISTS2=${W}/out/${changed_case}.rendered.png|${W}/out/${changed_case}.reference.png|${W}/out/${changed_case}.diff.png")

# The pass rule at its boundary, end to end: exactly max_fraction of the pixels over passes, one
# pixel more fails; a difference equal to the threshold is not over.
harness_paths(boundary)
mvr_harness_selftest(boundary -DCLEAN=${W}
  "-DSTEP1=${BASE}" "-DMATCH1=reference .*harness.png written"
  "-DSTEP2=${PNG}|alter|${W}/base/harness.png|${W}/at-limit/harness.png|10|0|3"
  "-DSTEP3=${PNG}|alter|${W}/base/harness.png|${W}/over-limit/harness.png|11|0|3"
  "-DSTEP4=${PNG}|alter|${W}/base/harness.png|${W}/at-threshold/harness.png|1024|1|2"
  "-DSTEP5=${HARNESS}|--refs|${W}/at-limit|--out|${W}/out"
  "-DMATCH5=reference: ok, 0.9766% of pixels over 2/255 .10 px.*variant1.*reference: ok, 0.9766% of pixels over 2/255 .10 px"
  "-DSTEP6=${HARNESS}|--refs|${W}/over-limit|--out|${W}/out" -DRC6=1
  "-DMATCH6=FAIL harness: differs from .*1.0742% of pixels over 2/255 .11 px"
  "-DEXISTS6=${W}/out/harness.diff.png"
  "-DSTEP7=${HARNESS}|--refs|${W}/at-threshold|--out|${W}/out"
  "-DMATCH7=reference: ok, 0.0000% of pixels over 2/255 .0 px., max diff 2/255"
  "-DMISSING7=${W}/out/harness.diff.png")

# The diff image shows a difference in alpha only (12 pixels, over the 10 allowed).
harness_paths(alpha-diff)
mvr_harness_selftest(alpha-diff -DCLEAN=${W}
  "-DSTEP1=${BASE}"
  "-DSTEP2=${PNG}|alter|${W}/base/harness.png|${W}/alpha/harness.png|12|3|40"
  "-DSTEP3=${HARNESS}|--refs|${W}/alpha|--out|${W}/out" -DRC3=1
  "-DMATCH3=FAIL harness: differs from .*.12 px., max diff 40/255 at .0, 0. .R 0 G 0 B 0 A 40."
  "-DSTEP4=${PNG}|count-nonblack|${W}/out/harness.diff.png|12")

# An unreadable reference (truncated in the pixel data, or in the signature) is a mismatch: exit 1,
# the rendered image written; --update replaces it, after which the case passes.
harness_paths(corrupt-reference)
mvr_harness_selftest(corrupt-reference -DCLEAN=${W}
  "-DSTEP1=${BASE}"
  "-DSTEP2=${PNG}|truncate|${W}/base/harness.png|${W}/bad/harness.png|100"
  "-DSTEP3=${PNG}|truncate|${W}/base/harness.png|${W}/bad-header/harness.png|5"
  "-DSTEP4=${HARNESS}|--refs|${W}/bad|--out|${W}/out" -DRC4=1
  "-DMATCH4=FAIL harness: cannot read reference image .*create it with: .*--update"
  "-DEXISTS4=${W}/out/harness.rendered.png"
  "-DSTEP5=${HARNESS}|--refs|${W}/bad-header|--out|${W}/out" -DRC5=1
  "-DMATCH5=FAIL harness: cannot read reference image"
  "-DSTEP6=${HARNESS}|--refs|${W}/bad|--out|${W}/out|--update"
  "-DMATCH6=replacing it: cannot read.*reference .*harness.png written"
  "-DSTEP7=${HARNESS}|--refs|${W}/bad|--out|${W}/out" "-DMATCH7=reference: ok, identical"
  "-DMISSING7=${W}/out/harness.rendered.png")

# Failure images of an earlier run are removed at the start of each variant (other files stay).
harness_paths(stale-failures)
set(stale "")
foreach(tag harness harness.variant1)
  foreach(suffix rendered reference diff oracle oracle-diff)
    list(APPEND stale ${W}/out/${tag}.${suffix}.png)
  endforeach()
endforeach()
string(REPLACE ";" "|" stale "${stale}")
mvr_harness_selftest(stale-failures -DCLEAN=${W} "-DTOUCH=${stale}|${W}/out/other.diff.png"
  "-DSTEP1=${BASE}"
  "-DSTEP2=${HARNESS}|--refs|${W}/base|--out|${W}/out" "-DMATCH2=removed stale .*harness.diff.png"
  "-DMISSING2=${stale}" "-DEXISTS2=${W}/out/other.diff.png")

# A non-finite or out-of-[0, 1] value in the float image fails the case even where the 8-bit image
# (clamped on readback) matches the reference and the clamped value would match the oracle.
harness_paths(invalid-float)
set(ORACLE "${H}|--case|${ST}/harness-oracle.json|--backend|${MVR_TEST_GL_BACKEND}|--tolerances|${ST}/tolerances.json|--refs|${W}/base|--out|${W}/out")
mvr_harness_selftest(invalid-float -DCLEAN=${W}
  "-DSTEP1=${BASE}"
  "-DSTEP2=${ORACLE}" "-DMATCH2=oracle: ok"
  "-DSTEP3=${HARNESS}|--refs|${W}/base|--out|${W}/out|--selftest-corrupt-float|nan" -DRC3=1
  "-DMATCH3=float image: 1 non-finite, 0 out-of-.0,1. values.*FAIL harness: the rendered float image holds invalid values.*pixel .0, 0. channel R = nan.*FAIL harness: invalid float image, although its 8-bit image matches .*: 1 non-finite and 0 out-of-.0,1. values in the rendered float image; identical"
  "-DSTEP4=${HARNESS}|--refs|${W}/base|--out|${W}/out|--selftest-corrupt-float|inf" -DRC4=1
  "-DMATCH4=FAIL harness: invalid float image, although its 8-bit image matches .*: 1 non-finite and 0 out-of-.0,1. values in the rendered float image; identical"
  "-DSTEP5=${HARNESS}|--refs|${W}/base|--out|${W}/out|--selftest-corrupt-float|range" -DRC5=1
  "-DMATCH5=FAIL harness: invalid float image, although its 8-bit image matches .*: 0 non-finite and 1 out-of-.0,1. values in the rendered float image; identical"
  "-DSTEP6=${ORACLE}|--selftest-corrupt-float|nan" -DRC6=1
  "-DMATCH6=FAIL harness-oracle: differs from the CPU oracle: 1 non-finite and 0 out-of-.0,1. values"
  "-DSTEP7=${ORACLE}|--selftest-corrupt-float|range" -DRC7=1
  "-DMATCH7=FAIL harness-oracle: differs from the CPU oracle: 0 non-finite and 1 out-of-.0,1. values")
