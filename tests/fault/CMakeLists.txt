# Fault suite (CTest label `fault`): signals and failing writes during full-data renders (fault.sh).
if(NOT TARGET mvr)
  return()
endif()
# The shim that signals the process in the middle of a write (inject_signal.c).
add_library(mvr_fault_inject SHARED inject_signal.c)
target_link_libraries(mvr_fault_inject PRIVATE ${CMAKE_DL_LIBS})
foreach(sig INT TERM KILL)
  foreach(what kill-render kill-writes)
    add_test(NAME fault.${what}.${sig}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault.sh $<TARGET_FILE:mvr> ${MVR_TEST_GL_BACKEND}
                     ${CMAKE_CURRENT_BINARY_DIR}/work-${what}-${sig} ${what} ${sig} $<TARGET_FILE:mvr_fault_inject>)
    set_tests_properties(fault.${what}.${sig} PROPERTIES LABELS fault TIMEOUT 300)
  endforeach()
endforeach()
add_test(NAME fault.write-failure
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault.sh $<TARGET_FILE:mvr> ${MVR_TEST_GL_BACKEND}
                 ${CMAKE_CURRENT_BINARY_DIR}/work-write-failure write-failure)
set_tests_properties(fault.write-failure PROPERTIES LABELS fault TIMEOUT 300)
