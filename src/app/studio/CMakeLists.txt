# mvr-studio: the standalone Qt application. The window is a library of its own so the GUI tests
# (tests/ui) drive the very MainWindow users see.
add_library(mvr_studio_lib STATIC MainWindow.cpp MainWindow.h EmbedRunner.cpp EmbedRunner.h EmbedDialog.cpp EmbedDialog.h
            DockScrollArea.cpp DockScrollArea.h)
set_target_properties(mvr_studio_lib PROPERTIES AUTOMOC ON)
target_include_directories(mvr_studio_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(mvr_studio_lib PUBLIC mvr::ui)
target_compile_definitions(mvr_studio_lib PRIVATE MVR_VERSION="${PROJECT_VERSION}"
  # EmbedRunner::locate: the venv cmake/setup-venv.sh makes in this source tree
  MVR_EMBED_VENV_BIN="${PROJECT_SOURCE_DIR}/datasets-scripts/.venv/bin")
mvr_warnings(mvr_studio_lib)

add_executable(mvr-studio main.cpp)
set_target_properties(mvr-studio PROPERTIES AUTOMOC ON)
target_link_libraries(mvr-studio PRIVATE mvr_studio_lib)
mvr_warnings(mvr-studio)
install(TARGETS mvr-studio RUNTIME DESTINATION bin)
