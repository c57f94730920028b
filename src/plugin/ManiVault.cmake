# Finds the ManiVault SDK and, when found, builds mvr's ManiVault plugins (src/plugin/view, src/plugin/loader).
# Sets the global property MVR_MANIVAULT_FOUND (tests/manivault reads it) and, when found, the
# function mvr_manivault_plugin(target) that gives a plugin target ManiVault's headers (as SYSTEM
# includes, so their warnings do not break -Werror builds), libraries and the Plugins output folder.
set(MVR_MANIVAULT_DIR "" CACHE PATH "ManiVault SDK's CMake folder (<install>/cmake/mv); empty = ManiVault_DIR")
option(MVR_BUILD_MANIVAULT "Build the ManiVault Studio plugins when the ManiVault SDK is found" ON)
set_property(GLOBAL PROPERTY MVR_MANIVAULT_FOUND OFF)
if(NOT MVR_BUILD_MANIVAULT)
  message(STATUS "ManiVault plugins: off (MVR_BUILD_MANIVAULT=OFF)")
  return()
endif()
if(NOT TARGET mvr_ui)
  message(STATUS "ManiVault plugins: not built (they need mvr::ui, MVR_BUILD_UI=OFF)")
  return()
endif()

set(_mvr_mv_hints)
if(MVR_MANIVAULT_DIR)
  list(APPEND _mvr_mv_hints "${MVR_MANIVAULT_DIR}")
endif()
if(DEFINED ENV{ManiVault_DIR})
  list(APPEND _mvr_mv_hints "$ENV{ManiVault_DIR}")
endif()
find_package(ManiVault CONFIG QUIET COMPONENTS Core PointData ImageData HINTS ${_mvr_mv_hints})
if(ManiVault_FOUND)
  find_package(Qt6 QUIET COMPONENTS Network)
endif()
if(NOT ManiVault_FOUND OR NOT TARGET Qt6::Network)
  if(ManiVault_FOUND)
    set(_why "Qt6 Network not found")
  else()
    set(_why "set ManiVault_DIR=<ManiVault install>/cmake/mv or MVR_MANIVAULT_DIR")
  endif()
  message(STATUS "ManiVault SDK not found: the ManiVault plugins are not built (${_why})")
  return()
endif()

# ManiVault_INCLUDE_DIR is <install>/$<CONFIGURATION>/include; an SDK holds one configuration
# (Release here), so use the folder that exists for any build type of mvr.
set(MVR_MANIVAULT_INCLUDE "${ManiVault_INSTALL_DIR}/${CMAKE_BUILD_TYPE}/include")
if(NOT EXISTS "${MVR_MANIVAULT_INCLUDE}")
  file(GLOB _mvr_mv_incs LIST_DIRECTORIES true "${ManiVault_INSTALL_DIR}/*/include")
  list(GET _mvr_mv_incs 0 MVR_MANIVAULT_INCLUDE)
endif()
get_filename_component(MVR_MANIVAULT_RUNTIME "${MVR_MANIVAULT_INCLUDE}" DIRECTORY)
set(MVR_MANIVAULT_STUDIO "${MVR_MANIVAULT_RUNTIME}/ManiVault Studio")
# tests/manivault builds a plugin too: make the imported targets visible there.
foreach(t ManiVault::Core ManiVault::PointData Qt6::Network)
  get_target_property(_mvr_global ${t} IMPORTED_GLOBAL)
  if(NOT _mvr_global)
    set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
endforeach()
set_property(GLOBAL PROPERTY MVR_MANIVAULT_FOUND ON)
set_property(GLOBAL PROPERTY MVR_MANIVAULT_RUNTIME "${MVR_MANIVAULT_RUNTIME}")
message(STATUS "ManiVault SDK ${ManiVault_VERSION} found (${ManiVault_DIR}): building the ManiVault plugins "
               "(Studio: ${MVR_MANIVAULT_RUNTIME})")

# Plugins land in <build>/manivault/Plugins; `cmake --install <build> --component mvr_manivault
# --prefix "<ManiVault install>/Release"` copies the user-facing ones into Studio's Plugins folder.
set(MVR_MANIVAULT_PLUGIN_DIR "${PROJECT_BINARY_DIR}/manivault/Plugins")
set_property(GLOBAL PROPERTY MVR_MANIVAULT_PLUGIN_DIR "${MVR_MANIVAULT_PLUGIN_DIR}")
set_property(GLOBAL PROPERTY MVR_MANIVAULT_INCLUDE "${MVR_MANIVAULT_INCLUDE}")
function(mvr_manivault_plugin target)
  # Called from other folders too: read the SDK's paths from global properties.
  get_property(MVR_MANIVAULT_INCLUDE GLOBAL PROPERTY MVR_MANIVAULT_INCLUDE)
  get_property(MVR_MANIVAULT_PLUGIN_DIR GLOBAL PROPERTY MVR_MANIVAULT_PLUGIN_DIR)
  set_target_properties(${target} PROPERTIES AUTOMOC ON PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY "${MVR_MANIVAULT_PLUGIN_DIR}"
                                             CXX_VISIBILITY_PRESET default)
  target_include_directories(${target} SYSTEM PRIVATE "${MVR_MANIVAULT_INCLUDE}")
  # The imported targets carry no include folders; their headers are the SDK's, not ours.
  target_link_libraries(${target} PRIVATE ManiVault::Core ManiVault::PointData Qt6::Network mvr::ui)
  mvr_warnings(${target})
endfunction()

add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/view)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/loader)
