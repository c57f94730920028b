# UI tests (label `ui`). The widget tests need no GL and run on Qt's offscreen platform; the
# studio tests open mvr-studio's MainWindow with a real GL 4.5 core context under xvfb-run
# (Qt 6.4's offscreen platform gives no usable GL context). See README.md for updating the
# screenshot reference.
if(NOT TARGET mvr_ui)
  return()
endif()

add_executable(mvr_ui_tests UiTestMain.cpp UiTestUtil.h SceneDocumentTest.cpp TfEditorTest.cpp MaterialMatrixTest.cpp
                            SettingsPanelTest.cpp RegionOfInterestTest.cpp RegionTestUtil.h
                            EmbeddingViewTest.cpp)
set_target_properties(mvr_ui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(mvr_ui_tests PRIVATE mvr::ui Qt6::Test)
target_compile_definitions(mvr_ui_tests PRIVATE MVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mvr_warnings(mvr_ui_tests)
foreach(cls SceneDocumentTest TfEditorTest MaterialMatrixTest SettingsPanelTest RegionOfInterestTest EmbeddingViewTest)
  add_test(NAME ui.widgets.${cls} COMMAND mvr_ui_tests ${cls})
  set_tests_properties(ui.widgets.${cls} PROPERTIES LABELS ui TIMEOUT 60)
  set_property(TEST ui.widgets.${cls} APPEND PROPERTY ENVIRONMENT QT_QPA_PLATFORM=offscreen)
endforeach()

if(NOT TARGET mvr_studio_lib)
  return()
endif()
find_program(MVR_XVFB_RUN xvfb-run)
add_executable(mvr_studio_gui_tests UiTestMain.cpp UiTestUtil.h StudioTestUtil.h StudioGuiTest.cpp
                                    ProgressiveViewTest.cpp ViewMenuTest.cpp ResponsiveViewTest.cpp LayoutTest.cpp
                                    FeedbackTest.cpp RegionOfInterestStudioTest.cpp RegionTestUtil.h
                                    EmbedFlowTest.cpp View3dTest.cpp)
set_target_properties(mvr_studio_gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(mvr_studio_gui_tests PRIVATE mvr_studio_lib Qt6::Test)
target_compile_definitions(mvr_studio_gui_tests PRIVATE MVR_UI_GL_TESTS=1 MVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       MVR_UI_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out"
                                                       MVR_TEST_VERSION="${PROJECT_VERSION}")
mvr_warnings(mvr_studio_gui_tests)
if(NOT MVR_XVFB_RUN)
  # Not a silent skip: without xvfb-run the ui.studio.* tests would simply be missing from ctest.
  message(FATAL_ERROR "xvfb-run not found: the mvr-studio GUI tests (ui.studio.*) need it. Install the "
                      "Debian package xvfb (cmake/setup-debian.sh), or configure with -DMVR_BUILD_TESTS=OFF "
                      "or -DMVR_BUILD_UI=OFF.")
endif()
set(MVR_STUDIO_TESTS
    first-frame StudioGuiTest firstFrameMatchesHeadless
    render-on-change StudioGuiTest rendersOnlyOnChange
    every-mode StudioGuiTest everyModeRendersOrExplains
    context-replacement StudioGuiTest contextReplacementRecreatesResources
    save-reopen StudioGuiTest saveAndReopenThroughTheWindow
    screenshot StudioGuiTest screenshotMatchesReference
    progressive ProgressiveViewTest rendersProgressivelyToTheHeadlessImage
    progressive-cancel ProgressiveViewTest cancelKeepsThePartialImageAndResumes
    progressive-camera ProgressiveViewTest cameraMoveRestartsTheRun
    progressive-tf-edit ProgressiveViewTest tfEditRecompositesWithoutSearch
    progressive-search-edit ProgressiveViewTest searchOnlyEditKeepsTheIndex
    progressive-index ProgressiveViewTest indexIsBuiltOffTheGuiThread
    progressive-close ProgressiveViewTest closingStopsTheIndexBuild
    progressive-field ProgressiveViewTest fieldIsBuiltOffTheGuiThread
    view-framing ViewMenuTest tallViewIsFittedAndPresetsWork
    responsive-menus ResponsiveViewTest menusOpenDuringAFullDataRun
    responsive-never-black ResponsiveViewTest neverBlackAndQuickFeedback
    responsive-busy ResponsiveViewTest busyIndicatorBeforeASlowModeSwitch
    layout-sizes LayoutTest fitsSmallAndLargeWindows
    layout-tf-canvas LayoutTest tfCanvasGetsTheSpaceFirst
    layout-shrink-enlarge LayoutTest shrinkingAndEnlargingKeepsTheDocksUsable
    layout-persistence LayoutTest layoutAndRecentFilesSurviveARestart
    region-overview RegionOfInterestStudioTest regionRendersAndOverviewReturns
    feedback-status FeedbackTest statusBarNamesEditsModesAndRuns
    feedback-help FeedbackTest helpListsShortcutsAndVersion
    view-wheel-zoom FeedbackTest wheelZoomIsFine
    embed-fake-run EmbedFlowTest fakeRunOpensTheScene
    embed-cancel EmbedFlowTest cancelKillsItAndLeavesNoScene
    embed-failure EmbedFlowTest failureShowsTheLogTail
    embed-missing EmbedFlowTest missingProgramSaysHowToInstall
    embed-real EmbedFlowTest realMvrEmbedOnATinyPhantom

    view-bbox View3dTest boundingBoxToggle
    view-axes View3dTest axesTriadFollowsTheCamera
    view-clip-outline View3dTest clipOutlineWhileChangedThenGone
    view-hover View3dTest hoverNamesTheVoxelAndItsStructure)
while(MVR_STUDIO_TESTS)
  list(POP_FRONT MVR_STUDIO_TESTS name cls fn)
  add_test(NAME ui.studio.${name}
           COMMAND ${MVR_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:mvr_studio_gui_tests> ${cls} ${fn})
  # xvfb-run -a picks a display number racily: one at a time.
  set_tests_properties(ui.studio.${name} PROPERTIES LABELS ui TIMEOUT 90 RESOURCE_LOCK xvfb)
  set_property(TEST ui.studio.${name} APPEND PROPERTY ENVIRONMENT QT_QPA_PLATFORM=xcb)
  set_property(TEST ui.studio.${name} APPEND PROPERTY ENVIRONMENT XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/xdg)
  if(MVR_SANITIZE)
    # Under Xvfb, LeakSanitizer reports blocks allocated by libdbus and from llvmpipe's JIT-compiled
    # code (no module to suppress by). Address and UB checks stay on; leak checking of our code is
    # covered by every other test.
    set_property(TEST ui.studio.${name} APPEND PROPERTY ENVIRONMENT ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
  endif()
endwhile()
# Full-data runs in a window of realistic size on a shared machine.
set_tests_properties(ui.studio.responsive-menus ui.studio.responsive-never-black PROPERTIES TIMEOUT 300)
# The real mvr-embed needs the datasets-scripts venv (cmake/setup-venv.sh); without it the test
# prints SKIP and CTest reports it skipped, never passed.
set_tests_properties(ui.studio.embed-real PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIP   : ")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/xdg)
