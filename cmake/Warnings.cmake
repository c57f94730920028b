# mvr_warnings(target): the project's warning set; -Werror when MVR_WERROR is on (CI).
add_library(mvr_warnings INTERFACE)
target_compile_options(mvr_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor -Wcast-align
   -Woverloaded-virtual -Wimplicit-fallthrough>
  $<$<BOOL:${MVR_WERROR}>:-Werror>)
function(mvr_warnings target)
  target_link_libraries(${target} PRIVATE mvr_warnings)
endfunction()
