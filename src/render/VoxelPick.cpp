#include "render/VoxelPick.h"

#include "core/RayGeometry.h"
#include "core/RenderMode.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mvr {

std::vector<glm::ivec3> rayVoxels(const Ray& ray, const glm::dvec3& lo, const glm::dvec3& hi, const glm::ivec3& size) {
    std::vector<glm::ivec3> out;
    const RaySpan span = intersectBox(ray.origin, ray.direction, lo, hi);
    if (!span.hit) return out;
    const glm::dvec3 p = ray.origin + ray.direction * span.tEnter;
    glm::ivec3 v = voxelInClip(glm::vec3(p), glm::vec3(lo), glm::vec3(hi), size);
    // The voxel range the clip box overlaps (voxelInClip's).
    glm::ivec3 vlo, vhi;
    for (int a = 0; a < 3; ++a) {
        vlo[a] = std::max(int(std::floor(lo[a])), 0);
        vhi[a] = std::max(vlo[a], std::min(int(std::ceil(hi[a])) - 1, size[a] - 1));
    }
    glm::ivec3 step(0);
    glm::dvec3 tMax(std::numeric_limits<double>::infinity()), tDelta(std::numeric_limits<double>::infinity());
    for (int a = 0; a < 3; ++a) {
        const double d = ray.direction[a];
        if (std::abs(d) < kParallelEps) continue;
        step[a] = d > 0 ? 1 : -1;
        const double boundary = d > 0 ? v[a] + 1.0 : double(v[a]);
        tMax[a] = (boundary - ray.origin[a]) / d;
        tDelta[a] = 1.0 / std::abs(d);
    }
    const int limit = size.x + size.y + size.z + 3;
    for (int i = 0; i < limit; ++i) {
        out.push_back(v);
        int a = 0;
        if (tMax[1] < tMax[a]) a = 1;
        if (tMax[2] < tMax[a]) a = 2;
        if (!(tMax[a] < span.tExit)) break;
        v[a] += step[a];
        if (v[a] < vlo[a] || v[a] > vhi[a]) break;
        tMax[a] += tDelta[a];
    }
    return out;
}

std::optional<VoxelPick> pickVoxel(const Scene& s, const Camera& camera, int width, int height, int px, int py,
                                   int topCount) {
    if (!s.volume || !s.embedding || s.volume->empty() || width <= 0 || height <= 0) return std::nullopt;
    if (px < 0 || py < 0 || px >= width || py >= height) return std::nullopt;
    const Volume& vol = *s.volume;
    if (s.embedding->size() != vol.voxelCount()) return std::nullopt;
    const glm::ivec3 size(vol.width(), vol.height(), vol.depth());
    const ClipBox box = clipBoxVoxels(glm::dvec3(size), s.settings.clipMin, s.settings.clipMax);
    const bool mip = modeInfo(s.settings.mode).family == ModeFamily::Mip;
    for (const glm::ivec3& v : rayVoxels(camera.pixelRay(px, py, width, height), box.lo, box.hi, size)) {
        const std::int64_t i = vol.index(v.x, v.y, v.z);
        if (vol.masked(i)) continue;
        const glm::dvec2 e = s.embedding->normalized(i);
        if (!mip && !(s.tf.colorAt(e).a > 0.f)) continue;
        VoxelPick out;
        out.voxel = v;
        const int m = s.tf.materialAt(e);
        if (m > 0) {
            out.region = m - 1;
            out.regionName = s.tf.region(m - 1).name;
            if (out.regionName.empty()) out.regionName = "region " + std::to_string(m);
        }
        std::vector<PickedChannel> ch;
        ch.reserve(std::size_t(vol.dims()));
        for (int k = 0; k < vol.dims(); ++k) {
            const ValueRange r = vol.unmaskedRange(k);
            const float value = vol.at(v.x, v.y, v.z, k);
            const double span = double(r.max) - double(r.min);
            ch.push_back({k, vol.dimensionName(k), value, span > 0.0 ? (double(value) - r.min) / span : 0.0});
        }
        const std::size_t n = std::min<std::size_t>(ch.size(), std::size_t(std::max(topCount, 0)));
        std::partial_sort(ch.begin(), ch.begin() + std::ptrdiff_t(n), ch.end(), [](const PickedChannel& a, const PickedChannel& b) {
            return a.rank != b.rank ? a.rank > b.rank : a.dim < b.dim;
        });
        ch.resize(n);
        out.top = std::move(ch);
        return out;
    }
    return std::nullopt;
}

std::string pickText(const VoxelPick& p) {
    std::string t = "voxel (" + std::to_string(p.voxel.x) + ", " + std::to_string(p.voxel.y) + ", " +
                    std::to_string(p.voxel.z) + ") · region " + (p.region >= 0 ? p.regionName : std::string("none"));
    for (std::size_t i = 0; i < p.top.size(); ++i) {
        char buf[64];
        std::snprintf(buf, sizeof buf, " %.4g (%.2f)", double(p.top[i].value), p.top[i].rank);
        t += (i == 0 ? " · " : ", ") + p.top[i].name + buf;
    }
    return t;
}

} // namespace mvr
