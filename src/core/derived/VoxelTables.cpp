#include "core/derived/VoxelTables.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mvr {

namespace {
void checkVoxelRange(const Volume& v, std::int64_t first, std::int64_t count) {
    if (first < 0 || count < 0 || first + count > v.voxelCount())
        throw std::out_of_range("voxel range [" + std::to_string(first) + ", " + std::to_string(first + count) +
                                ") outside a volume of " + std::to_string(v.voxelCount()) + " voxels");
}
} // namespace

void premultipliedColorVoxels(const Volume& v, const Embedding& e, const ColorTfImage& tf, std::int64_t first,
                              std::int64_t count, float* out) {
    e.requireSize(v.voxelCount());
    checkVoxelRange(v, first, count);
    for (std::int64_t i = first; i < first + count; ++i, out += 4) {
        if (v.masked(i)) {
            out[0] = out[1] = out[2] = out[3] = 0.f;
            continue;
        }
        const glm::dvec2 q = e.normalized(i);
        const Rgba& c = tf.at(texelIndex(q.x, tf.size), texelIndex(q.y, tf.size));
        out[0] = c.r * c.a;
        out[1] = c.g * c.a;
        out[2] = c.b * c.a;
        out[3] = c.a;
    }
}

void embeddingVoxels(const Volume& v, const Embedding& e, std::int64_t first, std::int64_t count, float* out) {
    e.requireSize(v.voxelCount());
    checkVoxelRange(v, first, count);
    for (std::int64_t i = first; i < first + count; ++i, out += 4) {
        out[0] = out[1] = out[2] = out[3] = 0.f;
        if (v.masked(i)) continue;
        const glm::dvec2 q = e.normalized(i);
        out[0] = float(q.x);
        out[1] = float(q.y);
        out[2] = 1.f;
    }
}

void channelVoxels(const Volume& v, int channel, std::int64_t first, std::int64_t count, float* out) {
    checkVoxelRange(v, first, count);
    const double s = channelScale(v, channel);
    for (std::int64_t i = first; i < first + count; ++i, out += 2) {
        out[0] = out[1] = 0.f;
        if (v.masked(i)) continue;
        out[0] = float(double(v.voxel(i)[channel]) * s);
        out[1] = 1.f;
    }
}

std::vector<float> premultipliedColorVolume(const Volume& v, const Embedding& e, const ColorTfImage& tf) {
    e.requireSize(v.voxelCount());
    std::vector<float> out(static_cast<std::size_t>(v.voxelCount() * 4));
    premultipliedColorVoxels(v, e, tf, 0, v.voxelCount(), out.data());
    return out;
}

std::vector<float> embeddingVolume(const Volume& v, const Embedding& e) {
    e.requireSize(v.voxelCount());
    std::vector<float> out(static_cast<std::size_t>(v.voxelCount() * 4));
    embeddingVoxels(v, e, 0, v.voxelCount(), out.data());
    return out;
}

double channelScale(const Volume& v, int channel) {
    const ValueRange r = v.range(channel);
    const double maxAbs = std::max(std::fabs(double(r.min)), std::fabs(double(r.max)));
    if (maxAbs == 0.0) return 1.0;
    const int e = std::ilogb(maxAbs);
    return e >= -40 && e <= 40 ? 1.0 : std::ldexp(1.0, -e);
}

std::vector<float> channelVolume(const Volume& v, int channel) {
    std::vector<float> out(2 * static_cast<std::size_t>(v.voxelCount()));
    channelVoxels(v, channel, 0, v.voxelCount(), out.data());
    return out;
}

std::vector<std::uint8_t> materialVolume(const Volume& v, const Embedding& e, const MaterialIdImage& ids) {
    const std::int64_t n = v.voxelCount();
    e.requireSize(n);
    std::vector<std::uint8_t> out(static_cast<std::size_t>(n), 0);
    for (std::int64_t i = 0; i < n; ++i) {
        if (v.masked(i)) continue;
        const glm::dvec2 q = e.normalized(i);
        out[std::size_t(i)] = ids.at(texelIndex(q.x, ids.size), texelIndex(q.y, ids.size));
    }
    return out;
}

} // namespace mvr
