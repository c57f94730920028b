#pragma once
// The trilinear footprint of a position, exactly as GL_LINEAR with CLAMP_TO_EDGE samples a 3-D
// texture whose texel centres lie at i + ½ (voxel i spans [i, i+1]): corners i0 = clamp(⌊p−½⌋),
// i1 = clamp(⌊p−½⌋ + 1), weights from the fractional part. Corner c uses bit 0/1/2 for x/y/z.
// `cell` numbers the (W+1)×(H+1)×(Z+1) dual cells (the clamped half cells at the faces included),
// so every position maps to exactly one cell and every cell to one corner set.
#include "core/Embedding.h"
#include "core/Volume.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mvr::pipeline {

struct Footprint {
    std::int64_t voxel[8];
    double weight[8];
    std::int64_t cell = 0;
    double frac[3]; // the fractional position in the cell (the weights' x, y, z), each in [0, 1]
};

inline std::int64_t cellCount(const VolumeSize& s) { return std::int64_t(s.x + 1) * (s.y + 1) * (s.z + 1); }

inline Footprint footprint(const glm::dvec3& p, const VolumeSize& s) {
    const int size[3] = {s.x, s.y, s.z};
    int i0[3], i1[3], c[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
        const double x = p[a] - 0.5;
        double fl = std::floor(x);
        // Far outside the volume (only for positions the planner never produces): keep the int safe.
        fl = std::clamp(fl, -1.0, double(size[a]));
        f[a] = std::clamp(x - fl, 0.0, 1.0);
        const int k = int(fl);
        i0[a] = std::clamp(k, 0, size[a] - 1);
        i1[a] = std::clamp(k + 1, 0, size[a] - 1);
        c[a] = std::clamp(k + 1, 0, size[a]);
    }
    Footprint fp;
    const std::int64_t sx = s.x, sxy = std::int64_t(s.x) * s.y;
    for (int k = 0; k < 8; ++k) {
        const int x = (k & 1) ? i1[0] : i0[0], y = (k & 2) ? i1[1] : i0[1], z = (k & 4) ? i1[2] : i0[2];
        fp.voxel[k] = x + sx * y + sxy * z;
        fp.weight[k] = ((k & 1) ? f[0] : 1 - f[0]) * ((k & 2) ? f[1] : 1 - f[1]) * ((k & 4) ? f[2] : 1 - f[2]);
    }
    fp.cell = c[0] + std::int64_t(s.x + 1) * (c[1] + std::int64_t(s.y + 1) * c[2]);
    for (int a = 0; a < 3; ++a) fp.frac[a] = f[a];
    return fp;
}

// Only the dual cell of a position (footprint(p, s).cell, without the weights).
inline std::int64_t cellOf(const glm::dvec3& p, const VolumeSize& s) {
    const int size[3] = {s.x, s.y, s.z};
    int c[3];
    for (int a = 0; a < 3; ++a) {
        const double fl = std::clamp(std::floor(p[a] - 0.5), -1.0, double(size[a]));
        c[a] = std::clamp(int(fl) + 1, 0, size[a]);
    }
    return c[0] + std::int64_t(s.x + 1) * (c[1] + std::int64_t(s.y + 1) * c[2]);
}

// The (x, y, z) of a dual cell, each in [0, extent].
inline void cellCoords(std::int64_t cell, const VolumeSize& s, int c[3]) {
    c[0] = int(cell % (s.x + 1));
    c[1] = int((cell / (s.x + 1)) % (s.y + 1));
    c[2] = int(cell / (std::int64_t(s.x + 1) * (s.y + 1)));
}

// The corner voxels of a dual cell (same clamping as footprint()).
inline void cellCorners(std::int64_t cell, const VolumeSize& s, std::int64_t out[8]) {
    int c[3];
    cellCoords(cell, s, c);
    const int size[3] = {s.x, s.y, s.z};
    int i0[3], i1[3];
    for (int a = 0; a < 3; ++a) {
        i0[a] = std::clamp(c[a] - 1, 0, size[a] - 1);
        i1[a] = std::clamp(c[a], 0, size[a] - 1);
    }
    for (int k = 0; k < 8; ++k) {
        const int x = (k & 1) ? i1[0] : i0[0], y = (k & 2) ? i1[1] : i0[1], z = (k & 4) ? i1[2] : i0[2];
        out[k] = x + std::int64_t(s.x) * y + std::int64_t(s.x) * s.y * z;
    }
}

// The tight-cell position of a sample: the o-weighted trilinear interpolation of its unmasked
// corners' own (normalised) embedding positions, o = Σ weights of those corners (the `embedded`
// mode's rule). `mask` null: no corner is masked. The caller guarantees o > 0. A corner's position
// is Embedding::normalized rounded to float, as Embedding::normalizedAll stores it: computed here
// instead of read from an N×2 copy (8 bytes per voxel the full-data modes no longer hold).
inline glm::vec2 interpolateOwn(const Footprint& fp, const Embedding& own, const Volume* mask) {
    double ax = 0.0, ay = 0.0, o = 0.0;
    for (int c = 0; c < 8; ++c) {
        if (mask && mask->masked(fp.voxel[c])) continue;
        const double w = fp.weight[c];
        const glm::vec2 q(own.normalized(fp.voxel[c]));
        o += w;
        ax += w * double(q.x);
        ay += w * double(q.y);
    }
    return glm::vec2(float(ax / o), float(ay / o));
}

} // namespace mvr::pipeline
