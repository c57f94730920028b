#pragma once
// The errors of `mvr bench-full` (FullDataBench.h): a configuration's positions on the measured
// rays against the truth's.
//
//   region error = fraction of the relevant samples whose TF region (the top-most region at the
//   position, i.e. its material id) differs from the truth; relevant = the non-air truth samples
//   up to where the truth's composite terminates (ERT), a sample the configuration did not resolve
//   there counts as differing.
//   region_error_in_tight = the part of the region error from resolved samples in tight cells
//   (interpolated, never searched; the rest comes from corner seeds, searches and samples past
//   an early termination), with relevant_tight the relevant samples there.
//   image error = per measured pixel, mean |Δ| over RGB and the fraction of pixels with a channel
//   off by more than 2/255 (CPU compositing of both position sets, same TF and background).
#include "core/TfTextures.h"
#include "pipeline/ColorRayCompositor.h"
#include "pipeline/RayPlan.h"
#include "pipeline/TightCellMap.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace mvr::bench {

struct ErrorStats {
    double region = 0, meanAbs = 0, over = 0;
    std::int64_t relevant = 0, differ = 0;
    // The part of `region` in tight cells (interpolated, never searched), when a map is given.
    std::int64_t relevantTight = 0, differTight = 0; // resolved and wrong
    std::int64_t unresolved = 0; // relevant samples after the configuration's ray terminated
};

// Positions `pos` with resolved prefixes `known` against truth positions `truth` (all resolved).
// With `tight`, the region errors of samples in its tight cells are counted apart as well.
ErrorStats compareWithTruth(const pipeline::RayPlan& plan, const std::vector<glm::vec2>& pos,
                            const std::vector<std::int32_t>& known, const std::vector<glm::vec2>& truth,
                            const pipeline::ColorRayCompositor& comp, const MaterialIdImage& ids, const glm::dvec4& bg,
                            const pipeline::TightCellMap* tight = nullptr, VolumeSize size = {});

} // namespace mvr::bench
