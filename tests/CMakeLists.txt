# Tests that need one GL backend but do not compare backends use this one: OSMesa where the build
# has it, else EGL (MVR_GL_BACKENDS, cmake/Dependencies.cmake, lists what the build has).
if(MVR_HAVE_OSMESA)
  set(MVR_TEST_GL_BACKEND osmesa)
else()
  set(MVR_TEST_GL_BACKEND egl)
endif()

add_subdirectory(unit)
foreach(dir render stress bench cli ui install manivault fault regress)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
