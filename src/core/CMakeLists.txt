# mvr::core — the model (no Qt, no GL).
file(GLOB_RECURSE MVR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mvr_core STATIC ${MVR_CORE_SOURCES})
add_library(mvr::core ALIAS mvr_core)
# PIC like every mvr library: the ManiVault plugin (a shared library) links them all.
set_target_properties(mvr_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
# Users include "core/Volume.h": the source folder here, <prefix>/include/mvr when installed.
target_include_directories(mvr_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                           $<INSTALL_INTERFACE:${MVR_INSTALL_INCLUDEDIR}>)
target_compile_features(mvr_core PUBLIC cxx_std_20)
target_link_libraries(mvr_core PUBLIC glm::glm nlohmann_json::nlohmann_json
                               PRIVATE mvr_nifti mvr_teem PNG::PNG ZLIB::ZLIB)
mvr_warnings(mvr_core)
