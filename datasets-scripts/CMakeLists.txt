# datasets-scripts: the Python package mvr_datasets (converters, embeddings, scene writing).
# Registers CTest tests that run in the venv made by cmake/setup-venv.sh:
#   datasets_pytest                 the package's pytest suite (label python)
#   datasets_realdata               `python -m mvr_datasets datasets realdata` into ${CMAKE_BINARY_DIR}/realdata
#   datasets_realdata_info_<name>   `mvr info <scene>` per written scene (exit code and output: shape,
#                                   points, regions, validation), only if the C++ target `mvr` exists
# A missing venv is not skipped: the tests then fail (run `bash cmake/setup-venv.sh`, or build the
# `datasets-venv` target).
cmake_minimum_required(VERSION 3.25)

set(MVR_DATASETS_DIR "${CMAKE_CURRENT_LIST_DIR}")
get_filename_component(_mvr_repo_root "${MVR_DATASETS_DIR}/.." ABSOLUTE)
if(NOT MVR_VENV_PYTHON)
  # == ${PROJECT_SOURCE_DIR}/datasets-scripts/.venv/bin/python in the mvr build
  set(MVR_VENV_PYTHON "${MVR_DATASETS_DIR}/.venv/bin/python" CACHE FILEPATH
      "Python of the datasets-scripts venv (made by cmake/setup-venv.sh)")
endif()
if(NOT EXISTS "${MVR_VENV_PYTHON}")
  message(STATUS "datasets-scripts: ${MVR_VENV_PYTHON} does not exist yet; run `bash cmake/setup-venv.sh` "
                 "(or build target datasets-venv) before ctest, otherwise the python tests fail")
endif()

set(MVR_REALDATA_DIR "${CMAKE_BINARY_DIR}/realdata" CACHE PATH "Output folder of the datasets_realdata test")
set(MVR_REALDATA_SCENES small_64D small_101D fmri1 CACHE INTERNAL "Scenes written by mvr-datasets realdata")

add_custom_target(datasets-venv
  COMMAND bash "${_mvr_repo_root}/cmake/setup-venv.sh"
  WORKING_DIRECTORY "${_mvr_repo_root}"
  COMMENT "Creating / verifying datasets-scripts/.venv from requirements.lock"
  USES_TERMINAL VERBATIM)

set(_mvr_py_env "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")

add_test(NAME datasets_pytest
  COMMAND "${MVR_VENV_PYTHON}" -m pytest -q -p no:cacheprovider "${MVR_DATASETS_DIR}/tests"
  WORKING_DIRECTORY "${MVR_DATASETS_DIR}")
set_tests_properties(datasets_pytest PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT "${_mvr_py_env}")

add_test(NAME datasets_realdata
  COMMAND "${MVR_VENV_PYTHON}" -m mvr_datasets datasets realdata --out "${MVR_REALDATA_DIR}" --seed 0
  WORKING_DIRECTORY "${MVR_DATASETS_DIR}")
set_tests_properties(datasets_realdata PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT "${_mvr_py_env}"
  FIXTURES_SETUP mvr_realdata)
# The committed scenes (tests/render/data/realdata, rendered by the real-* cases) are what the
# generator writes: the written files equal them byte for byte (realdata.py: no BLAS dependence).
add_test(NAME datasets_realdata_matches_committed
  COMMAND "${MVR_VENV_PYTHON}" -m mvr_datasets.realdata --compare "${MVR_REALDATA_DIR}"
          "${_mvr_repo_root}/tests/render/data/realdata" ${MVR_REALDATA_SCENES}
  WORKING_DIRECTORY "${MVR_DATASETS_DIR}")
set_tests_properties(datasets_realdata_matches_committed PROPERTIES LABELS python TIMEOUT 120
  ENVIRONMENT "${_mvr_py_env}" FIXTURES_REQUIRED mvr_realdata)

# `mvr info` checks, added at the end of the top-level directory so that the C++ target `mvr`
# is seen whether it is defined before or after add_subdirectory(datasets-scripts).
function(_mvr_datasets_add_info_tests)
  if(NOT TARGET mvr)
    message(STATUS "datasets-scripts: no target `mvr`; datasets_realdata_info_* tests not added")
    return()
  endif()
  # What `mvr info` must report for each scene (the datasets' shapes as realdata.py lists them, one
  # embedding point per voxel, at least one TF region, a valid scene); checked with the exit code
  # by tests/render/selftest/RunSteps.cmake.
  set(_shape_small_64D "10 x 10 x 10 voxels, D = 65 values per voxel;1000")
  set(_shape_small_101D "6 x 10 x 10 voxels, D = 102 values per voxel;600")
  set(_shape_fmri1 "10 x 10 x 18 voxels, D = 40 values per voxel;1800")
  foreach(name IN LISTS MVR_REALDATA_SCENES)
    list(GET _shape_${name} 0 _size)
    list(GET _shape_${name} 1 _points)
    add_test(NAME datasets_realdata_info_${name}
      COMMAND ${CMAKE_COMMAND} "-DSTEP1=$<TARGET_FILE:mvr>|info|${MVR_REALDATA_DIR}/${name}/scene.json"
              "-DMATCH1=scene +${name}: .*size +${_size} .*embedding .*points +${_points} .*tf +[1-9][0-9]* regions.*validation OK"
              -P "${CMAKE_SOURCE_DIR}/tests/render/selftest/RunSteps.cmake")
    set_tests_properties(datasets_realdata_info_${name} PROPERTIES LABELS python FIXTURES_REQUIRED mvr_realdata
      TIMEOUT 300)
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL _mvr_datasets_add_info_tests)
