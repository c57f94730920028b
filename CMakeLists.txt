cmake_minimum_required(VERSION 3.25)
project(mvr VERSION 0.1.0 DESCRIPTION "Multivariate volume renderer with embedding-painted transfer functions"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MVR_WERROR "Treat warnings as errors" OFF)
option(MVR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MVR_BUILD_TESTS "Build the test suite" ON)
option(MVR_BUILD_UI "Build the Qt user interface and mvr-studio" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
# Installed headers keep their path below src/: <prefix>/include/mvr/core/Volume.h.
set(MVR_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/mvr)
include(Warnings)
include(Sanitizers)
include(Dependencies)

add_subdirectory(src)
include(mvrInstall)

if(MVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/datasets-scripts/CMakeLists.txt)
    add_subdirectory(datasets-scripts)
  endif()
endif()
