add_subdirectory(core)
# Later layers are added as they appear.
foreach(dir ann pipeline render bench ui app plugin)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
