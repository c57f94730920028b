#include "pipeline/MaterialRayCompositor.h"

#include <algorithm>
#include <cmath>

namespace mvr::pipeline {

int MaterialRayCompositor::materialAt(const glm::vec2& p) const {
    if (isAir(p)) return 0;
    return ids_.at(texelIndex(p.x, ids_.size), texelIndex(p.y, ids_.size));
}

int MaterialRayCompositor::voxelMaterialAt(const glm::dvec3& p) const {
    if (voxelMaterials_.empty()) return 0;
    const int x = std::clamp(int(std::floor(p.x)), 0, size_.x - 1);
    const int y = std::clamp(int(std::floor(p.y)), 0, size_.y - 1);
    const int z = std::clamp(int(std::floor(p.z)), 0, size_.z - 1);
    return voxelMaterials_[std::size_t(x + std::int64_t(size_.x) * (y + std::int64_t(size_.y) * z))];
}

void MaterialRayCompositor::advanceTo(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos,
                                      std::int32_t known, bool complete, double ert) const {
    const std::int32_t n = ray.samples;
    known = std::min(known, n);
    auto idAt = [&](std::int32_t j) { return materialAt(pos[std::min(j, n - 1)]); };
    auto composite = [&](const Rgba& t, double a) {
        const double w = (1.0 - s.acc.a) * a;
        s.acc += glm::dvec4(w * glm::dvec3(t.r, t.g, t.b), w);
    };
    if (s.next == 0 && s.prev1 < 0) {
        if (known < 1) return;
        // The ray's material before sample 0: air through a face, the first material when the
        // ray starts inside the box (tEnter is clamped to the near plane, so it is exactly 0).
        const int outside = ray.tEnter <= 0.0 ? idAt(0) : 0;
        s.prev2 = s.prev1 = outside;
        s.current = outside;
    }
    // Sample c needs c + 2 known (or the end of the ray: the last sample repeats).
    while (!s.terminated && s.next < n && (complete || s.next + 2 < known)) {
        const std::int32_t c = s.next;
        int m = idAt(c);
        if (clutter_ && s.prev2 == s.prev1 && idAt(c + 1) == idAt(c + 2) && m != s.prev1 && m != idAt(c + 1))
            m = voxelMaterialAt(ray.samplePosition(c, step_));
        if (m != s.current) {
            const Rgba& t = transitions_.at(m, s.current);
            if (t.a > 0.f) composite(t, std::min(double(t.a), 1.0));
            s.current = m;
        }
        const Rgba& in = transitions_.at(s.current, s.current);
        const double len = ray.segmentLength(c, step_);
        if (len > 0.0 && in.a > 0.f)
            composite(in, in.a >= 1.f ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(double(in.a), 0.0, 1.0), len));
        if (s.acc.a >= ert) s.terminated = true;
        s.prev2 = s.prev1;
        s.prev1 = m;
        ++s.next;
    }
}

} // namespace mvr::pipeline
