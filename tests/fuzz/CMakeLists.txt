# libFuzzer targets for every reader of mvr::core (issue 21): a separate build with clang, ASan,
# UBSan and LeakSanitizer, configured apart from the main (gcc) build:
#
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
#   cmake --build build/fuzz && ctest --test-dir build/fuzz -L fuzz
#
# (scripts/test.sh does this.) Each target runs for MVR_FUZZ_SECONDS on a scratch copy of its
# committed corpus (corpus/<target>, dictionaries in dict/); a crash, a leak, a timeout or an
# uncaught exception other than mvr::InputError fails the test and leaves the input in
# build/fuzz/artifacts/<target>/ (run_fuzz.sh prints how to replay it).
cmake_minimum_required(VERSION 3.25)
project(mvr_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(MVR_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz target runs under ctest")

get_filename_component(MVR_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
list(APPEND CMAKE_MODULE_PATH ${MVR_ROOT}/cmake)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
include(mvrSystemLibraries)

set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# mvr::core, instrumented for coverage (fuzzer-no-link) and the sanitizers.
file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${MVR_ROOT}/src/core/*.cpp)
add_library(mvr_core_fuzz STATIC ${core_sources})
target_include_directories(mvr_core_fuzz PUBLIC ${MVR_ROOT}/src)
target_compile_options(mvr_core_fuzz PUBLIC ${sanitize} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(mvr_core_fuzz PUBLIC glm::glm nlohmann_json::nlohmann_json mvr_nifti mvr_teem PNG::PNG ZLIB::ZLIB)

# The seed generator (make_corpus.py runs it; its output is committed under corpus/).
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE mvr_core_fuzz)
target_link_options(make_seeds PRIVATE ${sanitize})

enable_testing()
set(targets nifti nrrd nhdr raw npy csv f32 mask scene)
foreach(t ${targets})
  add_executable(fuzz_${t} fuzz_${t}.cpp FuzzFile.cpp)
  target_link_libraries(fuzz_${t} PRIVATE mvr_core_fuzz)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${sanitize})
  add_test(NAME fuzz.${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${t}> ${t}
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${MVR_FUZZ_SECONDS})
  set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
