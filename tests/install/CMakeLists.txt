# The installed package (label `install`): install this build into a scratch prefix, then build
# and run a small project of its own (consumer/) that does find_package(mvr CONFIG REQUIRED),
# links mvr::render and renders the phantom headless. It fails if the package is broken: a
# missing header, target or dependency, or a frame that shows nothing.
if(NOT TARGET mvr_render)
  return()
endif()
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/RunInstallTest.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 300)
