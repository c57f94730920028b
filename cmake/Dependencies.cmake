# Every external dependency, from Debian 12 packages (cmake/setup-debian.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
# nifticlib and teem (mvr_nifti, mvr_teem), shared with the installed package's mvrConfig.cmake.
include(mvrSystemLibraries)

# Neighbour search. OpenMP must be found before faiss (Debian's faiss 1.7.3 fails to generate otherwise).
find_package(OpenMP REQUIRED)
find_package(faiss CONFIG REQUIRED)
find_package(flann CONFIG REQUIRED)
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
# Header-only and used by mvr::ann's .cpp files alone: linked as $<BUILD_INTERFACE:mvr_hnswlib>,
# so the installed package does not need it.
add_library(mvr_hnswlib INTERFACE)
target_include_directories(mvr_hnswlib SYSTEM INTERFACE ${HNSWLIB_INCLUDE_DIR})

# Headless GL backends: EGL through CMake's FindOpenGL (package libegl-dev), OSMesa through
# pkg-config (package libosmesa6-dev). Each is optional, but a build needs at least one:
#   MVR_WITH_EGL / MVR_WITH_OSMESA = AUTO (default: use it if found), ON (required), OFF (left out).
# MVR_HAVE_EGL / MVR_HAVE_OSMESA say what this configuration has; MVR_GL_BACKENDS lists the
# names ("egl;osmesa") for the tests.
set(MVR_WITH_EGL AUTO CACHE STRING "Build the EGL headless GL backend: AUTO (if found), ON or OFF")
set(MVR_WITH_OSMESA AUTO CACHE STRING "Build the OSMesa headless GL backend: AUTO (if found), ON or OFF")
set_property(CACHE MVR_WITH_EGL PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE MVR_WITH_OSMESA PROPERTY STRINGS AUTO ON OFF)
set(OpenGL_GL_PREFERENCE GLVND)

set(MVR_HAVE_EGL OFF)
string(TOUPPER "${MVR_WITH_EGL}" _mvr_with)
if(_mvr_with STREQUAL "AUTO")
  find_package(OpenGL COMPONENTS EGL)
  set(MVR_HAVE_EGL ${OpenGL_EGL_FOUND})
elseif(MVR_WITH_EGL)
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  set(MVR_HAVE_EGL ON)
endif()

set(MVR_HAVE_OSMESA OFF)
string(TOUPPER "${MVR_WITH_OSMESA}" _mvr_with)
if(_mvr_with STREQUAL "AUTO")
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  set(MVR_HAVE_OSMESA ${OSMESA_FOUND})
elseif(MVR_WITH_OSMESA)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  set(MVR_HAVE_OSMESA ON)
endif()
unset(_mvr_with)

set(MVR_GL_BACKENDS "")
if(MVR_HAVE_EGL)
  list(APPEND MVR_GL_BACKENDS egl)
endif()
if(MVR_HAVE_OSMESA)
  list(APPEND MVR_GL_BACKENDS osmesa)
endif()
if(NOT MVR_GL_BACKENDS)
  message(FATAL_ERROR "mvr needs at least one headless GL backend, and this configuration has none: "
                      "EGL (Debian package libegl-dev, found through FindOpenGL; MVR_WITH_EGL=${MVR_WITH_EGL}) or "
                      "OSMesa (Debian package libosmesa6-dev, pkg-config osmesa; MVR_WITH_OSMESA=${MVR_WITH_OSMESA}). "
                      "Install one, or do not turn both off.")
endif()
message(STATUS "mvr headless GL backends: ${MVR_GL_BACKENDS}")

if(MVR_BUILD_UI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()

if(MVR_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
endif()
