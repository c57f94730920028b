# One GoogleTest executable per library; each test source lives in the folder of its library.
function(mvr_unit_tests name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE MVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mvr_warnings(${name})
  # Passive OpenMP waiting: spinning faiss/BLAS threads slow a loaded 2-core machine badly.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit ENVIRONMENT OMP_WAIT_POLICY=passive)
endfunction()

mvr_unit_tests(mvr_core_tests core mvr::core)
foreach(lib ann pipeline render bench)
  if(TARGET mvr_${lib})
    mvr_unit_tests(mvr_${lib}_tests ${lib} mvr::${lib})
  endif()
endforeach()
# Tests that only make sense with one backend or with both are compiled in only where they apply
# (never skipped at run time): the number of headless backends this build has.
if(TARGET mvr_render_tests)
  list(LENGTH MVR_GL_BACKENDS n_gl_backends)
  target_compile_definitions(mvr_render_tests PRIVATE MVR_TEST_GL_BACKENDS=${n_gl_backends})
endif()
