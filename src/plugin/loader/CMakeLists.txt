# "mvr volume" (libMvrVolumeLoader.so): the ManiVault Studio loader plugin (volume files and mvr
# scenes → Points datasets, a scene also opens "mvr Volume View"). Included from ../ManiVault.cmake
# only when the SDK is found.
add_library(MvrVolumeLoader MODULE MvrLoaderPlugin.h MvrLoaderPlugin.cpp LoadedFiles.h LoadedFiles.cpp
                                   MvrLoaderPlugin.json)
mvr_manivault_plugin(MvrVolumeLoader)
target_include_directories(MvrVolumeLoader PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
install(TARGETS MvrVolumeLoader LIBRARY DESTINATION Plugins COMPONENT mvr_manivault EXCLUDE_FROM_ALL)
