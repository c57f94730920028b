# Test set-up (run by the build, never by an install): a private Studio folder for the `manivault`
# tests. Studio loads plugins only from <its executable's folder>/Plugins (no variable or option;
# see ManiVault's PluginManager::loadPluginFactories), so the tests run a copy of the executable
# in STUDIO_DIR whose Plugins folder links the SDK's plugins and mvr's built ones. The SDK is only
# read. Inputs: SDK_RUNTIME (<install>/Release), STUDIO_DIR, MVR_PLUGINS (files separated by "|").
string(REPLACE "|" ";" MVR_PLUGINS "${MVR_PLUGINS}") # "|" separates them on the command line
file(MAKE_DIRECTORY "${STUDIO_DIR}/Plugins")
file(COPY_FILE "${SDK_RUNTIME}/ManiVault Studio" "${STUDIO_DIR}/ManiVault Studio" ONLY_IF_DIFFERENT)
file(GLOB sdk_plugins "${SDK_RUNTIME}/Plugins/*")
foreach(p IN LISTS sdk_plugins MVR_PLUGINS)
  get_filename_component(name "${p}" NAME)
  file(CREATE_LINK "${p}" "${STUDIO_DIR}/Plugins/${name}" SYMBOLIC)
endforeach()
