#pragma once
// The one place that turns FullDataParams into a backend. Build parameters go to the constructor,
// search parameters (ef, nprobe, checks) are applied too, `threads` becomes the build thread count
// (for hnswlib: 1 = deterministic build, 0 = all cores).
#include "ann/NeighborIndex.h"

#include <memory>

namespace mvr::ann {

// Throws InputError (file "<settings>", field settings.full_data.<name>) for out-of-range values.
std::unique_ptr<NeighborIndex> makeNeighborIndex(const FullDataParams& params);

} // namespace mvr::ann
