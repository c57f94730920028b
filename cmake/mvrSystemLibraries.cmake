# Libraries without a usable CMake package of their own, as IMPORTED targets: mvr_nifti
# (nifticlib's libnifti2 + libznz: NIfTI-1 and -2) and mvr_teem (NRRD). mvr::core links both
# privately, and as it is a static library its users link them too, so this file serves the build
# (cmake/Dependencies.cmake) and installed packages (mvrConfig.cmake includes it) alike.
# Needs ZLIB::ZLIB (find_package(ZLIB) first).

# Debian's NIFTIConfig.cmake names files under /usr/lib that the package does not ship, so find the
# libraries directly.
if(NOT TARGET mvr_nifti)
  find_path(MVR_NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
  find_library(MVR_NIFTI2_LIBRARY nifti2 REQUIRED)
  find_library(MVR_NIFTI_ZNZ_LIBRARY znz REQUIRED)
  add_library(mvr_nifti INTERFACE IMPORTED)
  target_include_directories(mvr_nifti SYSTEM INTERFACE ${MVR_NIFTI_INCLUDE_DIR})
  target_link_libraries(mvr_nifti INTERFACE ${MVR_NIFTI2_LIBRARY} ${MVR_NIFTI_ZNZ_LIBRARY} ZLIB::ZLIB m)
endif()

# Teem's installed CMake config points at its build tree; use the library and headers directly.
if(NOT TARGET mvr_teem)
  find_path(MVR_TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
  find_library(MVR_TEEM_LIBRARY teem REQUIRED)
  add_library(mvr_teem INTERFACE IMPORTED)
  target_include_directories(mvr_teem SYSTEM INTERFACE ${MVR_TEEM_INCLUDE_DIR})
  # mvr checks bzip2-encoded data with libbz2 itself before Teem reads it (NrrdFormat.cpp).
  find_package(BZip2 REQUIRED)
  target_link_libraries(mvr_teem INTERFACE ${MVR_TEEM_LIBRARY} BZip2::BZip2)
endif()
