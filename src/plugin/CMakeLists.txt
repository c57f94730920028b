# src/plugin — the ManiVault Studio adapter (planned, not written yet: see README.md).
#
# A ManiVault plugin is a shared library, so every static library it links must be compiled as
# position-independent code. Until the plugin exists, mvr_plugin_linkcheck stands in for it: a
# MODULE library (no ManiVault needed) built with the normal build that links what the plugin will
# link — mvr::ui, or with MVR_BUILD_UI=OFF the renderer and what it pulls in — with every object of
# every mvr library (WHOLE_ARCHIVE), so one non-PIC library fails the build with
# "relocation R_X86_64_PC32 ... recompile with -fPIC".
if(TARGET mvr_ui)
  set(MVR_LINKCHECK_LIB mvr_ui)
elseif(TARGET mvr_render)
  set(MVR_LINKCHECK_LIB mvr_render)
else()
  set(MVR_LINKCHECK_LIB mvr_core)
endif()
add_library(mvr_plugin_linkcheck MODULE linkcheck/PluginLinkCheck.cpp)
target_link_libraries(mvr_plugin_linkcheck PRIVATE ${MVR_LINKCHECK_LIB})
foreach(lib mvr_ui mvr_render mvr_glad mvr_pipeline mvr_ann mvr_core)
  if(TARGET ${lib})
    set_property(TARGET mvr_plugin_linkcheck PROPERTY LINK_LIBRARY_OVERRIDE_${lib} WHOLE_ARCHIVE)
  endif()
endforeach()
mvr_warnings(mvr_plugin_linkcheck)

# The ManiVault Studio plugins (view/), built only when the ManiVault v1.2 SDK is found. Where it is:
# the cache variable MVR_MANIVAULT_DIR or ManiVault_DIR (<install>/cmake/mv), or the environment
# variable ManiVault_DIR. Without it nothing below is built and the rest of the build is unchanged.
include(${CMAKE_CURRENT_SOURCE_DIR}/ManiVault.cmake)
