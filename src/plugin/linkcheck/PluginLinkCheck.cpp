// The one function of mvr_plugin_linkcheck, the stand-in for the ManiVault plugin's shared library
// (src/plugin/CMakeLists.txt): the check is that this module links at all.
#include "core/Scene.h"

extern "C" int mvr_plugin_linkcheck_scene_version() { return mvr::Scene::kVersion; }
