# mvr_warnings(target): the project's warning set; -Werror when MVR_WERROR is on (CI).
add_library(mvr_warnings INTERFACE)
target_compile_options(mvr_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor -Wcast-align
   -Woverloaded-virtual -Wimplicit-fallthrough>
  $<$<BOOL:${MVR_WERROR}>:-Werror>)
# Build-only: the flags are not part of any installed target's interface.
function(mvr_warnings target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:mvr_warnings>)
endfunction()
