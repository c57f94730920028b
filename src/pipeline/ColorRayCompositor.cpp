#include "pipeline/ColorRayCompositor.h"

#include <algorithm>
#include <cmath>

namespace mvr::pipeline {

RayCompositor::~RayCompositor() = default;

void ColorRayCompositor::advance(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                                 bool) const {
    const std::int32_t n = std::min(known, ray.samples);
    for (; s.next < n && !s.terminated; ++s.next) {
        const glm::vec2 p = pos[s.next];
        if (isAir(p)) continue;
        const glm::dvec4 c = sampleColorTfBilinear(tf_, p.x, p.y);
        if (c.a <= 0.0) continue;
        const double len = ray.segmentLength(s.next, step_);
        const double a = c.a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(c.a, 0.0, 1.0), len);
        const double w = (1.0 - s.acc.a) * a;
        s.acc += glm::dvec4(w * glm::dvec3(c), w);
        if (s.acc.a >= ert_) s.terminated = true;
    }
}

} // namespace mvr::pipeline
