#include "ui/RegionOfInterest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mvr::ui {

int RegionAxis::toFile(double c) const {
    const double x = double(lo) + c * double(f);
    return std::clamp(int(std::lround(x)), lo, top);
}

RegionFrame regionFrame(const VolumeRegion& shown, VolumeSize shownSize) {
    RegionFrame fr;
    const int n[3] = {shownSize.x, shownSize.y, shownSize.z};
    for (int a = 0; a < 3; ++a) {
        RegionAxis& ax = fr.axis[a];
        ax.lo = shown.min[a];
        ax.f = shown.downsample;
        ax.n = std::max(1, n[a]);
        ax.toEnd = shown.max[a] < 0;
        ax.top = ax.toEnd ? ax.lo + ax.n * ax.f : shown.max[a];
    }
    return fr;
}

VolumeRegion regionFromBox(const RegionFrame& frame, glm::ivec3 lo, glm::ivec3 hi, int f) {
    VolumeRegion r;
    r.downsample = f;
    for (int a = 0; a < 3; ++a) {
        const RegionAxis& ax = frame.axis[a];
        const int start = std::clamp(std::min(lo[a], hi[a]), ax.lo, ax.lastStart());
        const int end = std::clamp(std::max(lo[a], hi[a]), start + 1, ax.top);
        r.min[a] = start;
        r.max[a] = ax.toEnd && end == ax.top ? -1 : end;
    }
    return r;
}

VolumeSize regionResultSize(const RegionFrame& frame, const VolumeRegion& r) {
    int out[3];
    const int f = std::max(1, r.downsample);
    for (int a = 0; a < 3; ++a) {
        const int end = r.max[a] < 0 ? frame.axis[a].top : r.max[a];
        out[a] = std::max(0, (end - r.min[a] + f - 1) / f);
    }
    return {out[0], out[1], out[2]};
}

std::uint64_t regionBytes(VolumeSize size, int dims, bool mask) {
    const std::uint64_t perVoxel = 4ull * std::uint64_t(std::max(0, dims)) + 8ull + (mask ? 1ull : 0ull);
    return std::uint64_t(std::max<std::int64_t>(0, size.voxels())) * perVoxel;
}

std::string byteText(std::uint64_t bytes) {
    const char* const unit[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    double v = double(bytes);
    int u = 0;
    while (v >= 1024.0 && u < 4) v /= 1024.0, ++u;
    char buf[32];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", v, unit[u]);
    return buf;
}

std::vector<float> projectMax(const Volume& v, int channel, int z0, int z1) {
    const VolumeSize s = v.size();
    const int d = v.dims();
    channel = std::clamp(channel, 0, std::max(0, d - 1));
    z0 = std::clamp(z0, 0, s.z);
    z1 = std::clamp(z1, z0, s.z);
    float floor = std::numeric_limits<float>::infinity();
    for (std::int64_t i = 0; i < v.voxelCount(); ++i)
        if (!v.masked(i)) floor = std::min(floor, v.voxel(i)[channel]);
    if (!std::isfinite(floor)) floor = 0.f; // every voxel masked
    const std::size_t plane = std::size_t(s.x) * std::size_t(s.y);
    std::vector<float> out(plane, -std::numeric_limits<float>::infinity());
    for (int z = z0; z < z1; ++z)
        for (std::size_t p = 0; p < plane; ++p) {
            const std::int64_t i = std::int64_t(p) + std::int64_t(z) * std::int64_t(plane);
            if (v.masked(i)) continue; // background
            out[p] = std::max(out[p], v.voxel(i)[channel]);
        }
    for (float& x : out)
        if (!std::isfinite(x)) x = floor;
    return out;
}

} // namespace mvr::ui
