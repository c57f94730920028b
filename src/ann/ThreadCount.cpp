#include "ann/ThreadCount.h"

#include <omp.h>

namespace mvr::ann {

int resolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

} // namespace mvr::ann
