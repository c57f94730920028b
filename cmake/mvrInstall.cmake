# The installed package: `cmake --install <build> [--prefix P]` puts the libraries under P/lib, their
# headers under P/include/mvr (so `#include "core/Volume.h"` works as in the tree), and
# P/lib/cmake/mvr/{mvrConfig,mvrConfigVersion,mvrTargets}.cmake, with which another project does
#   find_package(mvr CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE mvr::render)   # or mvr::core, mvr::ann, mvr::pipeline, mvr::ui
# tests/install builds such a project (tests/install/consumer) against a fresh install.
include(CMakePackageConfigHelpers)

set(MVR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mvr)
set(MVR_EXPORTED_LIBS "")
foreach(lib core ann pipeline glad render ui)
  if(TARGET mvr_${lib})
    list(APPEND MVR_EXPORTED_LIBS mvr_${lib})
  endif()
endforeach()
install(TARGETS ${MVR_EXPORTED_LIBS} EXPORT mvrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT mvrTargets NAMESPACE mvr:: FILE mvrTargets.cmake DESTINATION ${MVR_INSTALL_CMAKEDIR})

# Every header of the libraries, keeping its path below src/ (render/gl/glad/include holds glad's).
foreach(lib core ann pipeline render ui)
  if(TARGET mvr_${lib})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${lib}/ DESTINATION ${MVR_INSTALL_INCLUDEDIR}/${lib}
            FILES_MATCHING PATTERN "*.h")
  endif()
endforeach()

# What mvrConfig.cmake needs to know about this build.
set(MVR_PACKAGE_HAVE_UI OFF)
if(TARGET mvr_ui)
  set(MVR_PACKAGE_HAVE_UI ON)
endif()
set(MVR_PACKAGE_EGL_TARGET OFF) # OpenGL::EGL on the link line rather than libEGL's path
if(MVR_HAVE_EGL AND NOT OPENGL_egl_LIBRARY)
  set(MVR_PACKAGE_EGL_TARGET ON)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/mvrConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/mvrConfig.cmake
                              INSTALL_DESTINATION ${MVR_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mvrConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mvrConfig.cmake ${PROJECT_BINARY_DIR}/mvrConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/mvrSystemLibraries.cmake
        DESTINATION ${MVR_INSTALL_CMAKEDIR})
