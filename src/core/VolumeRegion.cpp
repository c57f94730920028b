#include "core/VolumeRegion.h"

#include "core/Error.h"

#include <cerrno>
#include <cstdlib>

namespace mvr {

namespace {

const char* const kAxis[3] = {"x", "y", "z"};

std::string ivec(const glm::ivec3& v) {
    return "[" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + "]";
}

} // namespace

int VolumeRegion::keptCoordinate(int lo, int hi, int b) const {
    const int f = downsample;
    const int start = lo + b * f;
    const int end = std::min(start + f, hi);
    return start + (end - start - 1) / 2;
}

void VolumeRegion::resolve(VolumeSize full, glm::ivec3& lo, glm::ivec3& hi, const std::string& source) const {
    if (downsample < 1 || downsample > kMaxDownsample)
        throw InputError(source, "volume.region.downsample", "a reduction factor in [1, " + std::to_string(kMaxDownsample) + "]",
                         std::to_string(downsample));
    const int ext[3] = {full.x, full.y, full.z};
    for (int a = 0; a < 3; ++a) {
        lo[a] = min[a];
        hi[a] = max[a] < 0 ? ext[a] : max[a];
        if (min[a] < 0 || min[a] >= ext[a])
            throw InputError(source, "volume.region.min",
                             std::string("a start in [0, ") + std::to_string(ext[a]) + ") on " + kAxis[a] +
                                 " (the volume is " + std::to_string(full.x) + "x" + std::to_string(full.y) + "x" +
                                 std::to_string(full.z) + ")",
                             ivec(min));
        if (max[a] >= 0 && (max[a] <= min[a] || max[a] > ext[a]))
            throw InputError(source, "volume.region.max",
                             std::string("an end in (") + std::to_string(min[a]) + ", " + std::to_string(ext[a]) +
                                 "] on " + kAxis[a] + " (exclusive; -1 = the volume's end)",
                             ivec(max));
    }
}

VolumeSize VolumeRegion::resultSize(VolumeSize full, const std::string& source) const {
    glm::ivec3 lo, hi;
    resolve(full, lo, hi, source);
    const int f = downsample;
    return {(hi.x - lo.x + f - 1) / f, (hi.y - lo.y + f - 1) / f, (hi.z - lo.z + f - 1) / f};
}

std::vector<std::int64_t> VolumeRegion::sourceVoxels(VolumeSize full, const std::string& source) const {
    glm::ivec3 lo, hi;
    resolve(full, lo, hi, source);
    const VolumeSize out = resultSize(full, source);
    std::vector<std::int64_t> v;
    v.reserve(std::size_t(out.voxels()));
    for (int z = 0; z < out.z; ++z) {
        const std::int64_t sz = keptCoordinate(lo.z, hi.z, z);
        for (int y = 0; y < out.y; ++y) {
            const std::int64_t sy = keptCoordinate(lo.y, hi.y, y);
            for (int x = 0; x < out.x; ++x)
                v.push_back(keptCoordinate(lo.x, hi.x, x) + full.x * (sy + std::int64_t(full.y) * sz));
        }
    }
    return v;
}

VolumeRegion parseRoiText(const std::string& text, const std::string& source) {
    VolumeRegion r;
    auto bad = [&](const std::string& why) {
        return InputError(source, "--roi", "x0:x1,y0:y1,z0:z1 (half-open voxel ranges; an empty bound = start or end)",
                          "\"" + text + "\" (" + why + ")");
    };
    std::size_t pos = 0;
    for (int a = 0; a < 3; ++a) {
        const std::size_t comma = a < 2 ? text.find(',', pos) : text.size();
        if (comma == std::string::npos) throw bad("three ranges needed");
        const std::string part = text.substr(pos, comma - pos);
        const std::size_t colon = part.find(':');
        if (colon == std::string::npos) throw bad(std::string("no ':' in the ") + kAxis[a] + " range");
        auto number = [&](const std::string& s, int fallback) {
            if (s.empty()) return fallback;
            char* end = nullptr;
            errno = 0;
            const long v = std::strtol(s.c_str(), &end, 10);
            if (end != s.c_str() + s.size() || errno != 0 || v < 0 || v > Volume::kMaxExtent)
                throw bad("\"" + s + "\" is not a voxel coordinate in [0, " + std::to_string(Volume::kMaxExtent) + "]");
            return int(v);
        };
        r.min[a] = number(part.substr(0, colon), 0);
        r.max[a] = number(part.substr(colon + 1), -1);
        pos = comma + 1;
    }
    if (pos <= text.size() && text.find(',', pos) != std::string::npos) throw bad("more than three ranges");
    return r;
}

std::string roiText(const VolumeRegion& r) {
    std::string s;
    for (int a = 0; a < 3; ++a)
        s += (a ? "," : "") + std::to_string(r.min[a]) + ":" + (r.max[a] < 0 ? std::string() : std::to_string(r.max[a]));
    return s;
}

Volume extractRegion(const Volume& v, const VolumeRegion& r) {
    if (r.whole()) return v;
    const VolumeSize out = r.resultSize(v.size(), v.source());
    const std::vector<std::int64_t> src = r.sourceVoxels(v.size(), v.source());
    const int d = v.dims();
    std::vector<float> values;
    values.reserve(src.size() * std::size_t(d));
    for (std::int64_t s : src) values.insert(values.end(), v.voxel(s), v.voxel(s) + d);
    Volume res(out, d, std::move(values), v.source() + " (region " + roiText(r) + ", f " + std::to_string(r.downsample) + ")");
    if (v.hasMask()) {
        std::vector<std::uint8_t> mask;
        mask.reserve(src.size());
        for (std::int64_t s : src) mask.push_back(v.mask()[std::size_t(s)]);
        res.setMask(std::move(mask), v.source());
    }
    glm::ivec3 lo, hi;
    r.resolve(v.size(), lo, hi, v.source());
    const glm::ivec3 first(r.keptCoordinate(lo.x, hi.x, 0), r.keptCoordinate(lo.y, hi.y, 0), r.keptCoordinate(lo.z, hi.z, 0));
    res.setSpacing(v.spacing() * double(r.downsample));
    res.setOrigin(v.origin() + glm::dvec3(first) * v.spacing());
    std::vector<std::string> names;
    for (int k = 0; k < d && !v.dimensionNames().empty(); ++k) names.push_back(v.dimensionName(k));
    if (!names.empty()) res.setDimensionNames(std::move(names));
    return res;
}

std::vector<std::uint8_t> extractRegion(const std::vector<std::uint8_t>& mask, VolumeSize full, const VolumeRegion& r,
                                        const std::string& source) {
    if (r.whole() || mask.empty()) return mask;
    std::vector<std::uint8_t> out;
    const std::vector<std::int64_t> src = r.sourceVoxels(full, source);
    out.reserve(src.size());
    for (std::int64_t s : src) out.push_back(mask.at(std::size_t(s)));
    return out;
}

Embedding extractRegion(const Embedding& e, VolumeSize full, const VolumeRegion& r, const std::string& source) {
    if (r.whole()) return e;
    e.requireSize(full.voxels());
    std::vector<float> xy;
    const std::vector<std::int64_t> src = r.sourceVoxels(full, source);
    xy.reserve(src.size() * 2);
    for (std::int64_t s : src) {
        xy.push_back(e.raw()[std::size_t(2 * s)]);
        xy.push_back(e.raw()[std::size_t(2 * s + 1)]);
    }
    return Embedding(std::move(xy), e.bounds(), e.source());
}

} // namespace mvr
