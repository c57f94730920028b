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

void MaterialRayCompositor::advance(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                                    bool complete) const {
    const std::int32_t n = ray.samples;
    known = std::min(known, n);
    if (s.next == 0) {
        // Sample 0 is only ever "previous": the first centre is sample 1.
        if (known < 1) return;
        s.prev2 = -1;
        s.prev1 = materialAt(pos[0]);
        s.next = 1;
    }
    auto idAt = [&](std::int32_t j) { return materialAt(pos[std::min(j, n - 1)]); };
    // Centre i needs samples up to i + 2 (or the end of the ray, then the last one repeats).
    while (!s.terminated && s.next < n && (complete || s.next + 2 < known)) {
        const std::int32_t i = s.next;
        int cur = idAt(i);
        const int next1 = idAt(i + 1), next2 = idAt(i + 2);
        if (clutter_ && s.prev2 == s.prev1 && next1 == next2 && cur != s.prev1 && cur != next1)
            cur = voxelMaterialAt(ray.samplePosition(i, step_));
        const Rgba& t = transitions_.at(cur, s.prev1);
        if (t.a > 0.f) {
            double a = t.a;
            if (cur == s.prev1) {
                const double len = ray.segmentLength(i, step_);
                a = a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(a, 0.0, 1.0), len);
            } else {
                a = std::clamp(a, 0.0, 1.0);
            }
            const double w = (1.0 - s.acc.a) * a;
            s.acc += glm::dvec4(w * glm::dvec3(t.r, t.g, t.b), w);
            if (s.acc.a >= ert_) s.terminated = true;
        }
        s.prev2 = s.prev1;
        s.prev1 = cur;
        ++s.next;
    }
}

} // namespace mvr::pipeline
