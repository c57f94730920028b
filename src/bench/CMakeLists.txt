# mvr::bench — the benchmark harness as a library: the full-data configuration grid is data
# (full_data_grid.json, compiled in), parsed and checked against the settings schema.
set(grid_json ${CMAKE_CURRENT_SOURCE_DIR}/full_data_grid.json)
set(grid_cpp ${CMAKE_CURRENT_BINARY_DIR}/FullDataGridJson.cpp)
file(READ ${grid_json} MVR_GRID_JSON)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/FullDataGridJson.cpp.in ${grid_cpp} @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${grid_json})
file(GLOB MVR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mvr_bench STATIC ${MVR_BENCH_SOURCES} ${grid_cpp})
add_library(mvr::bench ALIAS mvr_bench)
set_target_properties(mvr_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(mvr_bench PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(mvr_bench PUBLIC mvr::core)
mvr_warnings(mvr_bench)
