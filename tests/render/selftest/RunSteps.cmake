# Runs the steps of one harness self-test and checks each: its exit code, its output and the files
# it leaves. CTest's PASS_REGULAR_EXPRESSION would ignore the exit code, so the tests go through here.
#
#   cmake -DCLEAN=dir|dir -DTOUCH=file|file
#         -DSTEP1=cmd|arg|… [-DRC1=n|nonzero] [-DMATCH1=regex] [-DNOMATCH1=regex] [-DEXISTS1=f|…] [-DMISSING1=f|…]
#         -DSTEP2=… -P RunSteps.cmake
#
# Lists are separated by "|". CLEAN folders are removed first and TOUCH files created (stale files
# for a test to see removed); then STEP1, STEP2, … run in order until one is not given. RC is the
# exit code the step must return (default 0; "nonzero" for any failure); MATCH / NOMATCH are regexes
# its combined stdout+stderr must / must not match; EXISTS / MISSING are files that must / must not
# exist after it.
function(split out value)
  string(REPLACE "|" ";" list "${value}")
  set(${out} "${list}" PARENT_SCOPE)
endfunction()

set(failed FALSE)
macro(fail msg)
  message(SEND_ERROR "step ${i}: ${msg}")
  set(failed TRUE)
endmacro()

split(clean "${CLEAN}")
foreach(d IN LISTS clean)
  file(REMOVE_RECURSE "${d}")
endforeach()
split(touch "${TOUCH}")
foreach(f IN LISTS touch)
  get_filename_component(dir "${f}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(WRITE "${f}" "stale\n")
endforeach()

foreach(i RANGE 1 20)
  if(NOT DEFINED STEP${i})
    break()
  endif()
  split(cmd "${STEP${i}}")
  string(REPLACE ";" " " shown "${cmd}")
  message(STATUS "step ${i}: ${shown}")
  execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("${out}")
  set(want 0)
  if(DEFINED RC${i})
    set(want "${RC${i}}")
  endif()
  if(want STREQUAL "nonzero")
    if(NOT rc MATCHES "^[0-9]+$" OR rc EQUAL 0)
      fail("exit code ${rc}, expected a failure (nonzero)")
    endif()
  elseif(NOT rc STREQUAL want)
    fail("exit code ${rc}, expected ${want}")
  endif()
  if(DEFINED MATCH${i} AND NOT out MATCHES "${MATCH${i}}")
    fail("output does not match \"${MATCH${i}}\"")
  endif()
  if(DEFINED NOMATCH${i} AND out MATCHES "${NOMATCH${i}}")
    fail("output matches \"${NOMATCH${i}}\"")
  endif()
  split(exists "${EXISTS${i}}")
  foreach(f IN LISTS exists)
    if(NOT EXISTS "${f}")
      fail("${f} does not exist")
    endif()
  endforeach()
  split(missing "${MISSING${i}}")
  foreach(f IN LISTS missing)
    if(EXISTS "${f}")
      fail("${f} exists (should not)")
    endif()
  endforeach()
  if(failed)
    message(FATAL_ERROR "self-test failed at step ${i}")
  endif()
endforeach()
