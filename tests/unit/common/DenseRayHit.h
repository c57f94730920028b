#pragma once
// The hover read-out's independent answer (render/VoxelPick.h is what it checks): the first voxel
// along a ray that the mode draws, found by sampling the ray every 0.002 voxels — no grid walk, no
// slab test. `mip`: every unmasked voxel is drawn; otherwise a voxel whose TF colour at its own
// embedding point has alpha > 0. Used by tests/unit/render/VoxelPickTest.cpp and tests/ui/View3dTest.cpp.
#include "core/Camera.h"
#include "core/Scene.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <optional>

namespace mvr::test {

inline std::optional<glm::ivec3> denseRayHit(const Scene& s, const Ray& r, bool mip = false) {
    const Volume& v = *s.volume;
    const glm::dvec3 n(v.width(), v.height(), v.depth());
    const glm::dvec3 lo = s.settings.clipMin * n, hi = s.settings.clipMax * n;
    const double far = glm::length(n) + glm::length(r.origin - n * 0.5) + 1.0;
    for (double t = 0.0; t < far; t += 0.002) {
        const glm::dvec3 p = r.origin + r.direction * t;
        if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x >= hi.x || p.y >= hi.y || p.z >= hi.z) continue;
        const glm::ivec3 c(std::floor(p.x), std::floor(p.y), std::floor(p.z));
        const std::int64_t i = v.index(c.x, c.y, c.z);
        if (v.masked(i)) continue;
        if (!mip && !(s.tf.colorAt(s.embedding->normalized(i)).a > 0.f)) continue;
        return c;
    }
    return std::nullopt;
}

} // namespace mvr::test
