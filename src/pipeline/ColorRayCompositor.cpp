#include "pipeline/ColorRayCompositor.h"

#include <algorithm>
#include <cmath>

namespace mvr::pipeline {

RayCompositor::~RayCompositor() = default;

void ColorRayCompositor::advanceTo(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos,
                                   std::int32_t known, bool, double ert) const {
    const std::int32_t n = std::min(known, ray.samples);
    const int size = tf_.size;
    const float scale = float(size);
    const Rgba* texels = tf_.texels.data();
    // All but the last segment have length Δ: cache (1 − α)^Δ for the last α seen (runs of
    // samples in one flat TF region repeat it).
    double lastA = -1.0, lastT = 1.0;
    for (; s.next < n && !s.terminated; ++s.next) {
        const glm::vec2 p = pos[s.next];
        if (isAir(p)) continue;
        // core's sampleColorTfBilinear, inlined with the texel coordinates in float (as the GLSL
        // texture() computes them): this loop is the whole cost of a TF-edit re-composite.
        const float x = p.x * scale - 0.5f, y = p.y * scale - 0.5f;
        const float fx = std::floor(x), fy = std::floor(y);
        const float ax = x - fx, ay = y - fy;
        const int ix = int(fx), iy = int(fy);
        const int x0 = std::clamp(ix, 0, size - 1), x1 = std::clamp(ix + 1, 0, size - 1);
        const int y0 = std::clamp(iy, 0, size - 1), y1 = std::clamp(iy + 1, 0, size - 1);
        const Rgba& t00 = texels[std::size_t(y0) * std::size_t(size) + std::size_t(x0)];
        const Rgba& t10 = texels[std::size_t(y0) * std::size_t(size) + std::size_t(x1)];
        const Rgba& t01 = texels[std::size_t(y1) * std::size_t(size) + std::size_t(x0)];
        const Rgba& t11 = texels[std::size_t(y1) * std::size_t(size) + std::size_t(x1)];
        const double w00 = double(1 - ax) * (1 - ay), w10 = double(ax) * (1 - ay), w01 = double(1 - ax) * ay,
                     w11 = double(ax) * ay;
        const double ca = w00 * t00.a + w10 * t10.a + w01 * t01.a + w11 * t11.a;
        if (ca <= 0.0) continue;
        const double len = ray.segmentLength(s.next, step_);
        double a;
        if (ca >= 1.0) {
            a = 1.0;
        } else if (len == step_) {
            if (ca != lastA) {
                lastA = ca;
                lastT = std::pow(1.0 - ca, len);
            }
            a = 1.0 - lastT;
        } else {
            a = 1.0 - std::pow(1.0 - std::clamp(ca, 0.0, 1.0), len);
        }
        // Premultiplied filtering, divided by the filtered alpha (sampleColorTfBilinear).
        const double p00 = w00 * t00.a, p10 = w10 * t10.a, p01 = w01 * t01.a, p11 = w11 * t11.a;
        const glm::dvec3 c = glm::dvec3(p00 * t00.r + p10 * t10.r + p01 * t01.r + p11 * t11.r,
                                        p00 * t00.g + p10 * t10.g + p01 * t01.g + p11 * t11.g,
                                        p00 * t00.b + p10 * t10.b + p01 * t01.b + p11 * t11.b) /
                             ca;
        const double w = (1.0 - s.acc.a) * a;
        s.acc += glm::dvec4(w * c, w);
        if (s.acc.a >= ert) s.terminated = true;
    }
}

glm::dvec4 compositeSolidSpan(const RayCompositor& comp, const PositionCache& cache, std::size_t r) {
    const PlannedRay& ray = cache.plan().rays[r];
    CompositeState st;
    st.next = cache.firstSolid(r);
    const std::int32_t end = std::min(cache.resolved(r), cache.lastSolid(r) + 1);
    if (st.next < end) comp.advance(st, ray, cache.rayPositions(r), end, end >= ray.samples);
    return st.acc;
}

} // namespace mvr::pipeline
