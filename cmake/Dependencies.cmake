# Every external dependency, from Debian 12 packages (cmake/setup-debian.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
# nifticlib: libnifti2 reads NIfTI-1 and -2. Debian's NIFTIConfig.cmake names files under /usr/lib
# that the package does not ship, so find the libraries directly.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
add_library(mvr_nifti INTERFACE)
target_include_directories(mvr_nifti SYSTEM INTERFACE ${NIFTI_INCLUDE_DIR})
target_link_libraries(mvr_nifti INTERFACE ${NIFTI2_LIBRARY} ${NIFTI_ZNZ_LIBRARY} ZLIB::ZLIB m)

# Teem's installed CMake config points at its build tree; use the library and headers directly.
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(TEEM_LIBRARY teem REQUIRED)
add_library(mvr_teem INTERFACE)
target_include_directories(mvr_teem SYSTEM INTERFACE ${TEEM_INCLUDE_DIR})
target_link_libraries(mvr_teem INTERFACE ${TEEM_LIBRARY})

# Neighbour search. OpenMP must be found before faiss (Debian's faiss 1.7.3 fails to generate otherwise).
find_package(OpenMP REQUIRED)
find_package(faiss CONFIG REQUIRED)
find_package(flann CONFIG REQUIRED)
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
add_library(mvr_hnswlib INTERFACE)
target_include_directories(mvr_hnswlib SYSTEM INTERFACE ${HNSWLIB_INCLUDE_DIR})

# Headless GL: OSMesa through pkg-config, EGL through CMake's FindOpenGL.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS EGL)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

if(MVR_BUILD_UI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()

if(MVR_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  find_package(benchmark CONFIG REQUIRED)
  include(GoogleTest)
endif()
