# mvr::pipeline — the full-data pipeline on the CPU side: ray planning and batching under a memory
# budget, sample collection (CPU path; the GPU path lives in src/render and implements the same
# SampleCollector interface), batched neighbour search, MST filter + aggregation, per-view position
# cache, progress and cancellation, and the camera-independent position field. No GL, no Qt.
file(GLOB_RECURSE MVR_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mvr_pipeline STATIC ${MVR_PIPELINE_SOURCES})
add_library(mvr::pipeline ALIAS mvr_pipeline)
set_target_properties(mvr_pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME pipeline)
target_include_directories(mvr_pipeline PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                               $<INSTALL_INTERFACE:${MVR_INSTALL_INCLUDEDIR}>)
target_link_libraries(mvr_pipeline PUBLIC mvr::core mvr::ann PRIVATE OpenMP::OpenMP_CXX)
mvr_warnings(mvr_pipeline)
