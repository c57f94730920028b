# cmake -DBUILD_DIR=<mvr build> -DWORK=<scratch folder> -DCONSUMER=<tests/install/consumer>
#       [-DGENERATOR=Ninja] [-DCXX=<compiler>] -P RunInstallTest.cmake
# Installs the build into WORK/prefix (never the system), then configures, builds and runs the
# consumer project against it. Any failing step fails the test with that step's output.
foreach(var BUILD_DIR WORK CONSUMER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "RunInstallTest.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(prefix "${WORK}/prefix")

function(step name)
  message(STATUS "[install test] ${name}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[install test] ${name} failed (exit ${rc})")
  endif()
endfunction()

step(install ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(file lib/cmake/mvr/mvrConfig.cmake lib/cmake/mvr/mvrConfigVersion.cmake lib/cmake/mvr/mvrTargets.cmake
             include/mvr/core/Volume.h include/mvr/render/Renderer.h)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "[install test] ${prefix}/${file} was not installed")
  endif()
endforeach()

set(gen_args "")
if(GENERATOR)
  list(APPEND gen_args -G "${GENERATOR}")
endif()
if(CXX)
  list(APPEND gen_args "-DCMAKE_CXX_COMPILER=${CXX}")
endif()
step(configure ${CMAKE_COMMAND} -S "${CONSUMER}" -B "${WORK}/consumer" ${gen_args}
     -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
step(build ${CMAKE_COMMAND} --build "${WORK}/consumer" -j2)
step(run "${WORK}/consumer/mvr_consumer")
