#include "core/RayGeometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mvr {

RaySpan intersectBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::max();
    for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < kParallelEps) {
            if (o[i] < lo[i] || o[i] > hi[i]) return {};
            continue;
        }
        const double inv = 1.0 / d[i];
        double a = (lo[i] - o[i]) * inv, b = (hi[i] - o[i]) * inv;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
    }
    if (!(t1 - t0 > kMinSpan)) return {};
    return {t0, t1, true};
}

std::int64_t sampleCount(const RaySpan& span, double step) {
    if (!span.hit) return 0;
    return std::max<std::int64_t>(1, std::int64_t(std::ceil(span.length() / step)));
}

ClipBox clipBoxVoxels(const glm::dvec3& size, const glm::dvec3& clipMin, const glm::dvec3& clipMax) {
    return {clipMin * size, clipMax * size};
}

glm::ivec3 voxelInClip(const glm::vec3& p, const glm::vec3& lo, const glm::vec3& hi, const glm::ivec3& size) {
    glm::ivec3 v;
    for (int a = 0; a < 3; ++a) {
        const int l = std::max(int(std::floor(lo[a])), 0);
        const int h = std::max(l, std::min(int(std::ceil(hi[a])) - 1, size[a] - 1));
        v[a] = std::clamp(int(std::floor(p[a])), l, h);
    }
    return v;
}

} // namespace mvr
