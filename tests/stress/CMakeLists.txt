# Numerical stress tests of the renderer (one GoogleTest executable, label "stress").
file(GLOB MVR_STRESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mvr_stress_tests ${MVR_STRESS_SOURCES})
target_link_libraries(mvr_stress_tests PRIVATE mvr::render GTest::gtest_main)
mvr_warnings(mvr_stress_tests)
gtest_discover_tests(mvr_stress_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stress TIMEOUT 300)
