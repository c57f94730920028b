# The `manivault` tests: ManiVault Studio under xvfb-run with the test-driver plugin (driver/,
# never installed), which opens mvr's view plugin on datasets it creates and compares the view
# with headless mvr renders. Registered only when the ManiVault SDK is found (src/plugin).
get_property(MVR_MANIVAULT_FOUND GLOBAL PROPERTY MVR_MANIVAULT_FOUND)
if(NOT MVR_MANIVAULT_FOUND)
  message(STATUS "ManiVault tests (label manivault): not registered, the ManiVault SDK was not found")
  return()
endif()
get_property(MVR_MANIVAULT_RUNTIME GLOBAL PROPERTY MVR_MANIVAULT_RUNTIME)
find_program(MVR_XVFB_RUN xvfb-run REQUIRED)

set(MVR_MV_STUDIO_DIR "${CMAKE_CURRENT_BINARY_DIR}/studio")
add_library(MvrTestDriver MODULE driver/MvrTestDriver.h driver/MvrTestDriver.cpp driver/MvrTestDriver.json
            driver/DriverSupport.h driver/DriverSupport.cpp driver/ViewCases.cpp driver/LoaderCases.cpp
            driver/TsneCases.cpp)
mvr_manivault_plugin(MvrTestDriver)
set_target_properties(MvrTestDriver PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${MVR_MV_STUDIO_DIR}/Plugins")
target_compile_definitions(MvrTestDriver PRIVATE MVR_UI_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
add_dependencies(MvrTestDriver MvrVolumeView MvrVolumeLoader)
add_custom_command(TARGET MvrTestDriver POST_BUILD
  COMMAND ${CMAKE_COMMAND} "-DSDK_RUNTIME=${MVR_MANIVAULT_RUNTIME}" "-DSTUDIO_DIR=${MVR_MV_STUDIO_DIR}"
          "-DMVR_PLUGINS=$<TARGET_FILE:MvrVolumeView>|$<TARGET_FILE:MvrVolumeLoader>" -P ${CMAKE_CURRENT_SOURCE_DIR}/SetupStudio.cmake
  COMMENT "Setting up the manivault tests' Studio folder (links the SDK's plugins and mvr's)" VERBATIM)

# The project cases: phase 1 saves it (and the view's image), phase 2 starts Studio with -p on it.
set(MVR_MV_PROJECT "${CMAKE_CURRENT_BINARY_DIR}/out/project/phantom.mv")
# The README's screenshot (docs/screenshots/README.md says how it is copied there).
set(MVR_MV_SCREENSHOT "${CMAKE_CURRENT_BINARY_DIR}/out/screenshot/manivault.png")

# name, case, extra environment (WILL_FAIL cases show that the comparison can fail), Studio's arguments
# separated by "|".
set(MVR_MV_TESTS
    render-modes modes "" ""
    render-modes-broken modes "MVR_MV_BREAK=1" ""
    tf-edit tf-edit "" ""
    progress progress "" ""
    progress-broken progress "MVR_MV_BREAK=1" ""
    bad-data bad-data "" ""
    project-save project-save "MVR_MV_PROJECT=${MVR_MV_PROJECT}" ""
    project-open project-open "MVR_MV_PROJECT=${MVR_MV_PROJECT}" "-p|${MVR_MV_PROJECT}"
    selection selection "" ""
    selection-broken selection "MVR_MV_BREAK=1" ""
    subset subset "" ""
    tsne tsne "" ""
    tsne-broken tsne "MVR_MV_BREAK=1" ""
    tsne-subset tsne-subset "" ""
    tsne-subset-broken tsne-subset "MVR_MV_BREAK=1" ""
    user-flow user-flow "" ""
    screenshot screenshot "MVR_MV_SCREENSHOT=${MVR_MV_SCREENSHOT}" ""
    loader-volume loader-volume "" ""
    loader-volume-broken loader-volume "MVR_MV_BREAK=1" ""
    loader-scene loader-scene "" ""
    loader-scene-broken loader-scene "MVR_MV_BREAK=1" ""
    loader-bad loader-bad "" ""
    loader-bad-broken loader-bad "MVR_MV_BREAK=1" "")
# The loader cases read the committed fmri1 scene and a phantom that `mvr phantom` writes first.
set(MVR_MV_PHANTOM_DIR "${CMAKE_CURRENT_BINARY_DIR}/out/loader-phantom")
set(MVR_MV_FMRI_DIR "${PROJECT_SOURCE_DIR}/tests/render/data/realdata/fmri1")
add_test(NAME manivault.loader-phantom-files
         COMMAND sh -c "rm -rf '${MVR_MV_PHANTOM_DIR}' && '$<TARGET_FILE:mvr>' phantom --out '${MVR_MV_PHANTOM_DIR}' --size 12 --dims 4 >/dev/null && test -s '${MVR_MV_PHANTOM_DIR}/scene.json'")
set_tests_properties(manivault.loader-phantom-files PROPERTIES LABELS manivault FIXTURES_SETUP mvr_mv_loader_phantom)
while(MVR_MV_TESTS)
  list(POP_FRONT MVR_MV_TESTS name case extra)
  list(POP_FRONT MVR_MV_TESTS args)
  string(REPLACE "|" ";" args "${args}") # "|" separates arguments
  add_test(NAME manivault.${name}
           COMMAND ${MVR_XVFB_RUN} -a -s "-screen 0 1600x1000x24" timeout -k 5 150 "${MVR_MV_STUDIO_DIR}/ManiVault Studio"
                   ${args})
  # xvfb-run -a picks a display number racily: one at a time (as the ui.studio tests).
  set(env MVR_MV_TEST=${case} MVR_MV_TIMEOUT_S=120 MVR_MV_OUT=${CMAKE_CURRENT_BINARY_DIR}/out/${name}
          MVR_MV_PHANTOM_DIR=${MVR_MV_PHANTOM_DIR} MVR_MV_FMRI_DIR=${MVR_MV_FMRI_DIR}
          HOME=${CMAKE_CURRENT_BINARY_DIR}/home XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/xdg QT_QPA_PLATFORM=xcb)
  if(extra)
    list(APPEND env ${extra})
  endif()
  set_tests_properties(manivault.${name} PROPERTIES LABELS manivault TIMEOUT 170 RESOURCE_LOCK xvfb
                       ENVIRONMENT "${env}")
  if(extra MATCHES "MVR_MV_BREAK")
    set_tests_properties(manivault.${name} PROPERTIES WILL_FAIL TRUE)
  endif()
endwhile()
foreach(t loader-volume loader-volume-broken loader-scene loader-scene-broken loader-bad loader-bad-broken)
  set_tests_properties(manivault.${t} PROPERTIES FIXTURES_REQUIRED mvr_mv_loader_phantom)
endforeach()
# Without ManiVault's t-SNE plugin these cases say so and CTest shows them as skipped.
set_tests_properties(manivault.tsne manivault.tsne-broken manivault.tsne-subset manivault.tsne-subset-broken
                     manivault.user-flow PROPERTIES SKIP_REGULAR_EXPRESSION "\\[mvr-test\\] SKIP")
set_tests_properties(manivault.project-save PROPERTIES FIXTURES_SETUP mvr_mv_project)
set_tests_properties(manivault.project-open PROPERTIES FIXTURES_REQUIRED mvr_mv_project)
