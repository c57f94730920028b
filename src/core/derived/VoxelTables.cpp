#include "core/derived/VoxelTables.h"

#include <algorithm>
#include <cmath>

namespace mvr {

std::vector<float> premultipliedColorVolume(const Volume& v, const Embedding& e, const ColorTfImage& tf) {
    const std::int64_t n = v.voxelCount();
    e.requireSize(n);
    std::vector<float> out(static_cast<std::size_t>(n * 4), 0.f);
    for (std::int64_t i = 0; i < n; ++i) {
        if (v.masked(i)) continue;
        const glm::dvec2 q = e.normalized(i);
        const Rgba& c = tf.at(texelIndex(q.x, tf.size), texelIndex(q.y, tf.size));
        float* o = out.data() + 4 * i;
        o[0] = c.r * c.a;
        o[1] = c.g * c.a;
        o[2] = c.b * c.a;
        o[3] = c.a;
    }
    return out;
}

std::vector<float> embeddingVolume(const Volume& v, const Embedding& e) {
    const std::int64_t n = v.voxelCount();
    e.requireSize(n);
    std::vector<float> out(static_cast<std::size_t>(n * 4), 0.f);
    for (std::int64_t i = 0; i < n; ++i) {
        if (v.masked(i)) continue;
        const glm::dvec2 q = e.normalized(i);
        float* o = out.data() + 4 * i;
        o[0] = float(q.x);
        o[1] = float(q.y);
        o[2] = 1.f;
    }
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
    const std::int64_t n = v.voxelCount();
    const double s = channelScale(v, channel);
    std::vector<float> out(2 * static_cast<std::size_t>(n), 0.f);
    for (std::int64_t i = 0; i < n; ++i) {
        if (v.masked(i)) continue;
        out[2 * std::size_t(i)] = float(double(v.voxel(i)[channel]) * s);
        out[2 * std::size_t(i) + 1] = 1.f;
    }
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
