#pragma once
// The CPU oracles' twin of a GL_LINEAR + CLAMP_TO_EDGE lookup of a C-channel float 3-D texture
// (texel centres at i + ½, voxel-space position p), accumulated in double.
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mvr {

template <int C>
glm::dvec4 sampleLinear3D(const float* data, const glm::ivec3& size, const glm::dvec3& p) {
    static_assert(C >= 1 && C <= 4);
    int i0[3], i1[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
        const double x = p[a] - 0.5;
        const double fl = std::floor(x);
        f[a] = x - fl;
        i0[a] = std::clamp(int(fl), 0, size[a] - 1);
        i1[a] = std::clamp(int(fl) + 1, 0, size[a] - 1);
    }
    glm::dvec4 acc(0.0);
    for (int c = 0; c < 8; ++c) {
        const int x = (c & 1) ? i1[0] : i0[0], y = (c & 2) ? i1[1] : i0[1], z = (c & 4) ? i1[2] : i0[2];
        const double w = ((c & 1) ? f[0] : 1 - f[0]) * ((c & 2) ? f[1] : 1 - f[1]) * ((c & 4) ? f[2] : 1 - f[2]);
        const float* t = data + C * (x + std::int64_t(size.x) * (y + std::int64_t(size.y) * z));
        for (int k = 0; k < C; ++k) acc[k] += w * t[k];
    }
    return acc;
}

} // namespace mvr
