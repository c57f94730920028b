#include "core/derived/BrickOccupancy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvr {

std::int64_t BrickGrid::occupiedCount() const {
    std::int64_t n = 0;
    for (auto o : occupied) n += o;
    return n;
}

glm::ivec3 brickCount(VolumeSize s, int b) {
    return {(s.x + b - 1) / b, (s.y + b - 1) / b, (s.z + b - 1) / b};
}

namespace {
// Calls f(brickIndex, x0, x1, y0, y1, z0, z1) with the dilated, clamped voxel range of each brick.
template <typename F>
void forEachBrickFootprint(VolumeSize s, int b, F&& f) {
    const glm::ivec3 n = brickCount(s, b);
    std::int64_t idx = 0;
    for (int bz = 0; bz < n.z; ++bz)
        for (int by = 0; by < n.y; ++by)
            for (int bx = 0; bx < n.x; ++bx, ++idx) {
                const int x0 = std::max(0, bx * b - 1), x1 = std::min(s.x - 1, bx * b + b);
                const int y0 = std::max(0, by * b - 1), y1 = std::min(s.y - 1, by * b + b);
                const int z0 = std::max(0, bz * b - 1), z1 = std::min(s.z - 1, bz * b + b);
                f(idx, x0, x1, y0, y1, z0, z1);
            }
}
} // namespace

namespace {
// Bricks whose footprint holds a voxel with visible(v) true.
template <typename Visible>
BrickGrid occupancyOfVisibleVoxels(VolumeSize s, int b, Visible&& visible) {
    BrickGrid g;
    g.brickSize = b;
    g.bricks = brickCount(s, b);
    g.occupied.assign(std::size_t(g.count()), 0);
    forEachBrickFootprint(s, b, [&](std::int64_t idx, int x0, int x1, int y0, int y1, int z0, int z1) {
        for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const std::int64_t v = x + std::int64_t(s.x) * (y + std::int64_t(s.y) * z);
                    if (visible(v)) {
                        g.occupied[std::size_t(idx)] = 1;
                        return;
                    }
                }
    });
    return g;
}
} // namespace

BrickGrid occupancyFromColorVolume(VolumeSize s, const std::vector<float>& rgba, int b) {
    if (rgba.size() != std::size_t(s.voxels()) * 4)
        throw std::invalid_argument("occupancyFromColorVolume: " + std::to_string(rgba.size()) + " floats for " +
                                    std::to_string(s.voxels()) + " voxels (4 each)");
    return occupancyOfVisibleVoxels(s, b, [&](std::int64_t v) { return rgba[std::size_t(4 * v + 3)] > 0.f; });
}

BrickGrid occupancyFromColorTf(const Volume& vol, const Embedding& e, const ColorTfImage& tf, int b) {
    e.requireSize(vol.voxelCount());
    return occupancyOfVisibleVoxels(vol.size(), b, [&](std::int64_t v) {
        if (vol.masked(v)) return false;
        const glm::dvec2 q = e.normalized(v);
        return tf.at(texelIndex(q.x, tf.size), texelIndex(q.y, tf.size)).a > 0.f;
    });
}

BrickEmbeddingBounds brickEmbeddingBounds(const Volume& v, const Embedding& e, int b) {
    BrickEmbeddingBounds out;
    out.brickSize = b;
    out.bricks = brickCount(v.size(), b);
    const std::int64_t nb = std::int64_t(out.bricks.x) * out.bricks.y * out.bricks.z;
    out.box.resize(std::size_t(4 * nb));
    const VolumeSize s = v.size();
    forEachBrickFootprint(s, b, [&](std::int64_t idx, int x0, int x1, int y0, int y1, int z0, int z1) {
        float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
        float hi[2] = {std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest()};
        for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const std::int64_t i = v.index(x, y, z);
                    if (v.masked(i)) continue;
                    const glm::dvec2 q = e.normalized(i);
                    lo[0] = std::min(lo[0], float(q.x));
                    lo[1] = std::min(lo[1], float(q.y));
                    hi[0] = std::max(hi[0], float(q.x));
                    hi[1] = std::max(hi[1], float(q.y));
                }
        float* o = out.box.data() + 4 * idx;
        o[0] = lo[0];
        o[1] = lo[1];
        o[2] = hi[0];
        o[3] = hi[1];
    });
    return out;
}

TfVisibility tfVisibility(const ColorTfImage& tf) {
    TfVisibility vis;
    vis.size = tf.size;
    const int n = tf.size;
    vis.sat.assign(std::size_t(n + 1) * std::size_t(n + 1), 0);
    std::uint64_t h = 1469598103934665603ull;
    for (int r = 0; r < n; ++r) {
        std::int32_t rowSum = 0;
        for (int x = 0; x < n; ++x) {
            const bool visible = tf.at(x, r).a > 0.f;
            rowSum += visible;
            vis.sat[std::size_t(r + 1) * std::size_t(n + 1) + std::size_t(x + 1)] =
                vis.sat[std::size_t(r) * std::size_t(n + 1) + std::size_t(x + 1)] + rowSum;
            h = (h ^ (visible ? 0x9Eu : 0x3Bu)) * 1099511628211ull;
        }
    }
    vis.hash = h;
    return vis;
}

bool TfVisibility::anyVisible(float u0, float v0, float u1, float v1) const {
    if (u0 > u1 || v0 > v1) return false;
    // Bilinear footprint of a lookup at u: texels floor(u·S − ½) and +1; one texel of margin more
    // covers the rounding of hardware filtering and of the interpolated position itself.
    auto lo = [&](float u) { return std::clamp(int(std::floor(u * float(size) - 0.5f)) - 1, 0, size - 1); };
    auto hi = [&](float u) { return std::clamp(int(std::floor(u * float(size) - 0.5f)) + 2, 0, size - 1); };
    const int x0 = lo(u0), x1 = hi(u1), r0 = lo(v0), r1 = hi(v1);
    const std::size_t w = std::size_t(size + 1);
    const std::int32_t count = sat[std::size_t(r1 + 1) * w + std::size_t(x1 + 1)] - sat[std::size_t(r0) * w + std::size_t(x1 + 1)] -
                               sat[std::size_t(r1 + 1) * w + std::size_t(x0)] + sat[std::size_t(r0) * w + std::size_t(x0)];
    return count > 0;
}

BrickGrid occupancyFromEmbedding(const BrickEmbeddingBounds& b, const TfVisibility& vis) {
    BrickGrid g;
    g.brickSize = b.brickSize;
    g.bricks = b.bricks;
    g.occupied.assign(std::size_t(g.count()), 0);
    for (std::int64_t i = 0; i < g.count(); ++i) {
        const float* box = b.box.data() + 4 * i;
        g.occupied[std::size_t(i)] = vis.anyVisible(box[0], box[1], box[2], box[3]) ? 1 : 0;
    }
    return g;
}

} // namespace mvr
