#pragma once
// One rule for every thread-count argument in mvr::ann: 0 (or less) = all cores the OpenMP runtime
// offers (omp_get_max_threads(), which honours OMP_NUM_THREADS).
namespace mvr::ann {

int resolveThreads(int threads);

} // namespace mvr::ann
