# "mvr Volume View" (libMvrVolumeView.so): the ManiVault Studio view plugin. Included from
# ../ManiVault.cmake only when the SDK is found.
add_library(MvrVolumeView MODULE MvrViewPlugin.h MvrViewPlugin.cpp SettingsActions.h SettingsActions.cpp DataBridge.h
                                 DataBridge.cpp MvrViewPlugin.json)
mvr_manivault_plugin(MvrVolumeView)
target_include_directories(MvrVolumeView PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
install(TARGETS MvrVolumeView LIBRARY DESTINATION Plugins COMPONENT mvr_manivault EXCLUDE_FROM_ALL)
