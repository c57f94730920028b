#include "pipeline/ColorRayCompositor.h"

#include <algorithm>
#include <cmath>

namespace mvr::pipeline {

RayCompositor::~RayCompositor() = default;

glm::dvec4 ColorRayCompositor::bilinear(const ColorTfImage& tf, double u, double v) {
    const int n = tf.size;
    const double x = u * n - 0.5, y = v * n - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const int x0 = std::clamp(int(fx), 0, n - 1), x1 = std::clamp(int(fx) + 1, 0, n - 1);
    const int y0 = std::clamp(int(fy), 0, n - 1), y1 = std::clamp(int(fy) + 1, 0, n - 1);
    auto t = [&](int xx, int yy) {
        const Rgba& c = tf.at(xx, yy);
        return glm::dvec4(c.r, c.g, c.b, c.a);
    };
    return (1 - ay) * ((1 - ax) * t(x0, y0) + ax * t(x1, y0)) + ay * ((1 - ax) * t(x0, y1) + ax * t(x1, y1));
}

void ColorRayCompositor::advance(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                                 bool) const {
    const std::int32_t n = std::min(known, ray.samples);
    for (; s.next < n && !s.terminated; ++s.next) {
        const glm::vec2 p = pos[s.next];
        if (isAir(p)) continue;
        const glm::dvec4 c = bilinear(tf_, p.x, p.y);
        if (c.a <= 0.0) continue;
        const double len = ray.segmentLength(s.next, step_);
        const double a = c.a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(c.a, 0.0, 1.0), len);
        const double w = (1.0 - s.acc.a) * a;
        s.acc += glm::dvec4(w * glm::dvec3(c), w);
        if (s.acc.a >= ert_) s.terminated = true;
    }
}

} // namespace mvr::pipeline
