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
add_library(MvrTestDriver MODULE driver/MvrTestDriver.h driver/MvrTestDriver.cpp driver/MvrTestDriver.json)
mvr_manivault_plugin(MvrTestDriver)
set_target_properties(MvrTestDriver PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${MVR_MV_STUDIO_DIR}/Plugins")
target_compile_definitions(MvrTestDriver PRIVATE MVR_UI_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
add_dependencies(MvrTestDriver MvrVolumeView)
add_custom_command(TARGET MvrTestDriver POST_BUILD
  COMMAND ${CMAKE_COMMAND} "-DSDK_RUNTIME=${MVR_MANIVAULT_RUNTIME}" "-DSTUDIO_DIR=${MVR_MV_STUDIO_DIR}"
          "-DMVR_PLUGINS=$<TARGET_FILE:MvrVolumeView>" -P ${CMAKE_CURRENT_SOURCE_DIR}/SetupStudio.cmake
  COMMENT "Setting up the manivault tests' Studio folder (links the SDK's plugins and mvr's)" VERBATIM)

# name, case, extra environment (WILL_FAIL cases show that the comparison can fail).
set(MVR_MV_TESTS
    render-modes modes ""
    render-modes-broken modes "MVR_MV_BREAK=1"
    tf-edit tf-edit ""
    bad-data bad-data "")
while(MVR_MV_TESTS)
  list(POP_FRONT MVR_MV_TESTS name case extra)
  add_test(NAME manivault.${name}
           COMMAND ${MVR_XVFB_RUN} -a -s "-screen 0 1280x1024x24" timeout -k 5 150 "${MVR_MV_STUDIO_DIR}/ManiVault Studio")
  # xvfb-run -a picks a display number racily: one at a time (as the ui.studio tests).
  set(env MVR_MV_TEST=${case} MVR_MV_TIMEOUT_S=120 MVR_MV_OUT=${CMAKE_CURRENT_BINARY_DIR}/out/${name}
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
