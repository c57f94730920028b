#pragma once
// Produces the D-dim data of planned samples: trilinear interpolation of the volume exactly like
// GL_LINEAR + CLAMP_TO_EDGE with texel centres at i + ½ (see Footprint). Masked voxels are
// excluded the way `embedded` mode excludes them: every voxel carries a weight o (0 masked, 1
// otherwise), the sample's weight is the interpolated o and its values are the interpolated o·x
// divided by it — so masked neighbours never drag the data, and a sample with o < ½ is air (the
// same rule and threshold as `embedded`, so both modes agree on the silhouette). Where o = 0 the
// values are 0.
//
// Implementations: CpuSampleCollector (here) and the GPU compute-shader collector in src/render
// (FullDataGpuCollector); tests hold them to the same samples within float tolerance.
#include "pipeline/RayPlan.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <span>
#include <string>

namespace mvr::pipeline {

// Samples [begin, begin + count) of plan.rays[ray], written from row `outOffset` on.
struct SampleSegment {
    std::uint32_t ray = 0;
    std::int32_t begin = 0, count = 0;
    std::int64_t outOffset = 0;
};

class SampleCollector {
public:
    virtual ~SampleCollector();
    virtual std::string name() const = 0;
    // values: rows × dims floats, weights: rows floats (rows = Σ count). Segments may come in any
    // order and must not overlap in the output. `points` (optional, rows entries): the voxel-space
    // position of every row whose weight is ≥ ½ (other rows are left as they are).
    virtual void collect(const RayPlan& plan, std::span<const SampleSegment> segments, float* values,
                         float* weights, glm::dvec3* points = nullptr) = 0;
};

} // namespace mvr::pipeline
