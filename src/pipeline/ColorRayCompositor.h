#pragma once
// `full` mode: colour = bilinear colour-TF lookup at the estimated position (the `embedded`
// mode's lookup: texel centres at (x+½)/S, CLAMP_TO_EDGE), air samples are skipped.
#include "core/TfTextures.h"
#include "pipeline/PositionCache.h"
#include "pipeline/RayCompositor.h"

namespace mvr::pipeline {

class ColorRayCompositor final : public RayCompositor {
public:
    // `tf` must outlive the compositor.
    ColorRayCompositor(const ColorTfImage& tf, double step, double ertThreshold)
        : RayCompositor(step, ertThreshold), tf_(tf) {}
    void advanceTo(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                   bool complete, double ert) const override;

private:
    const ColorTfImage& tf_;
};

// The `full` composite (premultiplied colour, alpha) of ray `r` of `cache` with `comp`: colour
// compositing skips air, so only the span from its first to its last non-air sample is walked.
glm::dvec4 compositeSolidSpan(const RayCompositor& comp, const PositionCache& cache, std::size_t r);

} // namespace mvr::pipeline
