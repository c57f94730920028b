# Image regression of the renderer: one CTest test per case file per GL backend (label `render`).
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
  foreach(backend osmesa egl)
    add_test(NAME render.${name}.${backend}
             COMMAND mvr_render_regress --case ${case} --backend ${backend} --out ${MVR_RENDER_OUT}/${backend})
    set_tests_properties(render.${name}.${backend} PROPERTIES LABELS render TIMEOUT 120)
  endforeach()
endforeach()

# The harness itself: a case without a reference must fail (not skip) and name the update command.
add_test(NAME render.harness.missing-reference
         COMMAND mvr_render_regress --case ${CMAKE_CURRENT_SOURCE_DIR}/selftest/missing-reference.json
                 --backend osmesa --refs ${CMAKE_CURRENT_BINARY_DIR}/no-refs --out ${MVR_RENDER_OUT}/selftest)
set_tests_properties(render.harness.missing-reference PROPERTIES
                     LABELS render TIMEOUT 120 PASS_REGULAR_EXPRESSION "no reference image.*create it with: .*--update")
