#pragma once
// The full-data search is scale-invariant in exact arithmetic (nearest neighbours, the MST filter
// and the estimator's weights do not change when every value is multiplied by one factor), but not
// in float: squared distances of values beyond ~2^63 overflow to +inf (every neighbour ties), and
// values below 2^-126 are denormals that a GPU flushes to zero. Issue 21 finding 5: ×1e20, ±FLT_MAX
// and ×1e-40 volumes lost most of the full-mode image.
//
// fullDataScale() is 1 for values whose largest magnitude is within [2^-40, 2^40] (every dataset
// seen so far: nothing changes for them), else the power of two that brings it into [1, 2).
// Multiplying by a power of two is exact (short of underflow of values 2^-126 smaller than the
// largest, which float distances cannot resolve anyway), so distances keep their order and the
// image is the unscaled volume's. workingVolume() returns that scaled copy (cached per volume
// revision, so repeated calls share one copy and one revision) or the volume itself.
#include "core/Volume.h"

#include <memory>

namespace mvr::pipeline {

double fullDataScale(const Volume& v);

// The volume the full-data pipeline, its index and its GPU collector work on.
std::shared_ptr<const Volume> workingVolume(const std::shared_ptr<const Volume>& v);
// The same for a volume not held by a shared_ptr: null when no scaling is needed (use `v`).
std::shared_ptr<const Volume> scaledCopyFor(const Volume& v);

} // namespace mvr::pipeline
