# CLI regressions of issue 21 (cli.sh; the file inputs here are read by tests/unit/core/io/HostileInputTest.cpp).
if(NOT TARGET mvr)
  return()
endif()
foreach(case fifo-scene out-first no-transitions)
  add_test(NAME regress.cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:mvr> ${MVR_TEST_GL_BACKEND}
                   ${CMAKE_CURRENT_BINARY_DIR}/work-${case} ${case})
  set_tests_properties(regress.cli.${case} PROPERTIES LABELS regress TIMEOUT 120)
endforeach()
