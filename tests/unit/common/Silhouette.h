#pragma once
// The pixels through which a camera sees the drawn voxels (the unmasked ones): every pixel's ray
// (Camera::pixelRay, the renderer's ray) is marched through the voxel grid in steps of 0.2 voxel.
// A plain geometric oracle for tests of framing and of what a TF shows, independent of the fit
// (core/CameraFraming.cpp) and of the renderer.
#include "core/Camera.h"
#include "core/Volume.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace mvr::test {

struct Silhouette {
    int width = 0, height = 0;
    std::vector<std::uint8_t> hit;                  // row 0 = top, 1 = the ray meets a drawn voxel
    int x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1; // the hit pixels' bounding box (x1 < 0: none)
    bool touchesBorder = false;
    std::int64_t count = 0;
};

inline bool rayBoxHit(const Ray& r, const glm::dvec3& n, double& t0, double& t1) {
    t0 = 0.0, t1 = 1e300;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(r.direction[a]) < 1e-15) {
            if (r.origin[a] < 0.0 || r.origin[a] > n[a]) return false;
            continue;
        }
        double ta = (0.0 - r.origin[a]) / r.direction[a], tb = (n[a] - r.origin[a]) / r.direction[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    return t0 < t1;
}

inline Silhouette silhouette(const Volume& v, const Camera& c, int w, int h) {
    const VolumeSize s = v.size();
    const glm::dvec3 n(s.x, s.y, s.z);
    Silhouette out;
    out.width = w, out.height = h;
    out.hit.assign(std::size_t(w) * std::size_t(h), 0);
    for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
            const Ray r = c.pixelRay(px, py, w, h);
            double t0, t1;
            if (!rayBoxHit(r, n, t0, t1)) continue;
            bool hit = false;
            for (double t = t0 + 1e-9; t < t1 && !hit; t += 0.2) {
                const glm::dvec3 p = r.origin + t * r.direction;
                const int x = std::clamp(int(std::floor(p.x)), 0, s.x - 1);
                const int y = std::clamp(int(std::floor(p.y)), 0, s.y - 1);
                const int z = std::clamp(int(std::floor(p.z)), 0, s.z - 1);
                hit = !v.masked(v.index(x, y, z));
            }
            if (!hit) continue;
            out.hit[std::size_t(py) * std::size_t(w) + std::size_t(px)] = 1;
            ++out.count;
            out.x0 = std::min(out.x0, px), out.x1 = std::max(out.x1, px);
            out.y0 = std::min(out.y0, py), out.y1 = std::max(out.y1, py);
            if (px == 0 || py == 0 || px == w - 1 || py == h - 1) out.touchesBorder = true;
        }
    return out;
}

} // namespace mvr::test
