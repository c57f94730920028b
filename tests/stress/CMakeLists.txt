# Numerical stress suite (CTest label `stress`; docs/architecture.md, "Mode passes"): one
# GoogleTest executable built from every tests/stress/*.cpp, so further stress tests only add a
# file here.
if(NOT TARGET mvr_render)
  return()
endif()
file(GLOB MVR_STRESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT MVR_STRESS_SOURCES)
  return()
endif()
add_executable(mvr_stress_tests ${MVR_STRESS_SOURCES})
target_link_libraries(mvr_stress_tests PRIVATE mvr::render GTest::gtest_main GTest::gmock)
# The unit tests' helpers (render/GlTestContext.h, render/MaterialTestUtil.h) are shared.
target_include_directories(mvr_stress_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(mvr_stress_tests PRIVATE MVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mvr_warnings(mvr_stress_tests)
gtest_discover_tests(mvr_stress_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress TIMEOUT 900)
