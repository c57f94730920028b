# mvr::ui — the Qt widgets the Qt hosts embed (mvr-studio; later the planned ManiVault plugin):
# SceneDocument (the Scene + undo stack), TF editor, material matrix, volume view, settings panel.
# They edit the Scene; the renderer reads it. Nothing here knows about ManiVault.
if(NOT MVR_BUILD_UI)
  return()
endif()

file(GLOB MVR_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(mvr_ui STATIC ${MVR_UI_SOURCES})
add_library(mvr::ui ALIAS mvr_ui)
set_target_properties(mvr_ui PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON EXPORT_NAME ui)
target_include_directories(mvr_ui PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                         $<INSTALL_INTERFACE:${MVR_INSTALL_INCLUDEDIR}>)
target_link_libraries(mvr_ui PUBLIC mvr::render Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets)
mvr_warnings(mvr_ui)
