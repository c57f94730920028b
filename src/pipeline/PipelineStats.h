#pragma once
// What one full-data run did and where its time went; summed over the batches of the run.
#include "pipeline/PositionResolver.h"
#include "pipeline/SampleClass.h"

#include <cstdint>

namespace mvr::pipeline {

struct PipelineStats {
    ResolveCounts counts;   // resolved samples by class
    ResolveTimings timings; // classify, search, estimate
    // direct: air and tight-unmasked samples resolved in place (DirectSpan), before collection.
    double indexSeconds = 0, planSeconds = 0, directSeconds = 0, collectSeconds = 0, ertSeconds = 0, totalSeconds = 0;
    std::int64_t batches = 0, waves = 0, retiredRays = 0, resumedRays = 0;
    std::int64_t plannedSamples = 0, rays = 0;
};

} // namespace mvr::pipeline
