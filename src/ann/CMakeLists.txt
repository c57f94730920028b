# mvr::ann — nearest-neighbour indexes over voxel D-vectors (hnswlib, faiss, FLANN, exact) and the
# on-disk index cache. The third-party headers are only included by .cpp files here (PRIVATE), so
# users of mvr::ann never see them.
file(GLOB_RECURSE MVR_ANN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(mvr_ann STATIC ${MVR_ANN_SOURCES})
add_library(mvr::ann ALIAS mvr_ann)
set_target_properties(mvr_ann PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ann)
target_link_libraries(mvr_ann PUBLIC mvr::core
                              PRIVATE faiss flann::flann_cpp $<BUILD_INTERFACE:mvr_hnswlib> OpenMP::OpenMP_CXX)
# Imported targets' include folders are SYSTEM already; say so explicitly for faiss and FLANN so a
# future NO_SYSTEM_FROM_IMPORTED does not make -Werror trip on their headers.
foreach(dep faiss flann::flann_cpp)
  get_target_property(_inc ${dep} INTERFACE_INCLUDE_DIRECTORIES)
  if(_inc)
    target_include_directories(mvr_ann SYSTEM PRIVATE ${_inc})
  endif()
endforeach()
mvr_warnings(mvr_ann)
# Its inner loops are axpys over the points: let GCC vectorise them (-O2 uses the very-cheap model).
# Its AVX2 clone must not fuse multiply-adds (GCC contracts by default in C++): the re-measured
# distances are the oracle's formula bit for bit, and results must not depend on the CPU.
set_source_files_properties(MixtureSearch.cpp KdTreeIndex.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")

# hnswlib 0.6.2 prefetches one link past the end of a full neighbour list (searchBaseLayer,
# `*(datal + j + 1)`): a 4-byte read past a malloc'd block, harmless in practice (it only forms a
# prefetch address) but fatal under AddressSanitizer. hnswlib is only instantiated in this file, so
# only it is built without ASan; UBSan stays on.
if(MVR_SANITIZE)
  set_source_files_properties(HnswIndex.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=address)
endif()
