#include "core/io/MappedVolume.h"

#include "core/Error.h"
#include "core/io/ByteOrder.h"
#include "core/io/MappedFile.h"

#include <cstdlib>
#include <cstring>
#include <memory>

namespace mvr::io {

namespace {

// A Volume's values as a window of a mapping (the mapping lives as long as any Volume copy).
class MappedValues final : public VolumeStorage {
public:
    MappedValues(std::shared_ptr<const MappedFile> f, std::uint64_t offset, std::size_t count)
        : file_(std::move(f)), offset_(offset), count_(count) {}
    const float* data() const override { return reinterpret_cast<const float*>(file_->data() + offset_); }
    std::size_t size() const override { return count_; }
    bool mapped() const override { return true; }
    void dropResident(std::size_t first, std::size_t count) const override {
        file_->dropResident(offset_ + std::uint64_t(first) * 4, std::uint64_t(count) * 4);
    }

private:
    std::shared_ptr<const MappedFile> file_;
    std::uint64_t offset_;
    std::size_t count_;
};

} // namespace

std::shared_ptr<const VolumeStorage> mappedFloats(std::shared_ptr<const MappedFile> file, std::uint64_t offset,
                                                  std::size_t count) {
    return std::make_shared<MappedValues>(std::move(file), offset, count);
}

Volume regionVolume(const DiskLayout& l, const VolumeRegion& region, VolumeSize out, std::vector<float> values) {
    const std::string source =
        region.whole() ? l.source
                       : l.source + " (region " + roiText(region) + ", f " + std::to_string(region.downsample) + ")";
    Volume v(out, l.dims, std::move(values), source);
    applyRegionMetadata(v, l, region);
    return v;
}

void applyRegionMetadata(Volume& v, const DiskLayout& l, const VolumeRegion& r) {
    glm::ivec3 lo, hi;
    r.resolve(l.size, lo, hi, l.source);
    const glm::ivec3 first(r.keptCoordinate(lo.x, hi.x, 0), r.keptCoordinate(lo.y, hi.y, 0), r.keptCoordinate(lo.z, hi.z, 0));
    v.setSpacing(l.spacing * double(r.downsample));
    v.setOrigin(l.origin + glm::dvec3(first) * l.spacing);
    if (!l.names.empty()) v.setDimensionNames(l.names);
}

bool mappingDisabled() {
    const char* e = std::getenv("MVR_NO_MMAP");
    return e && *e && std::strcmp(e, "0") != 0;
}

bool mapsWithoutCopy(const DiskLayout& l) {
    return l.type == ScalarType{'f', 4} && l.bigEndian == kHostBigEndian && (!l.componentsLast || l.dims == 1) &&
           l.offset % alignof(float) == 0;
}

Volume loadMapped(const DiskLayout& l, const VolumeRegion& region) {
    const std::int64_t n = Volume::checkedValueCount(l.size, l.dims, l.source);
    auto file = std::make_shared<const MappedFile>(l.file);
    if (file->size() < l.offset || file->size() - l.offset < l.bytes())
        throw InputError(l.source, "file length",
                         std::to_string(l.offset + l.bytes()) + " bytes (the data at offset " + std::to_string(l.offset) +
                             ": W·H·Z·D·" + std::to_string(l.type.size) + " = " + std::to_string(l.bytes()) + ")",
                         std::to_string(file->size()) + " bytes");
    if (region.whole() && mapsWithoutCopy(l)) {
        Volume v(l.size, l.dims, std::make_shared<MappedValues>(file, l.offset, std::size_t(n)), l.source);
        applyRegionMetadata(v, l, region);
        return v;
    }

    // Decode the region's rows from the mapping (only they are read), giving each source slice's
    // pages back once its rows are decoded.
    glm::ivec3 lo, hi;
    region.resolve(l.size, lo, hi, l.source);
    const VolumeSize out = region.resultSize(l.size, l.source);
    std::vector<int> xs(std::size_t(out.x)), ys(std::size_t(out.y)), zs(std::size_t(out.z));
    for (int i = 0; i < out.x; ++i) xs[std::size_t(i)] = region.keptCoordinate(lo.x, hi.x, i);
    for (int i = 0; i < out.y; ++i) ys[std::size_t(i)] = region.keptCoordinate(lo.y, hi.y, i);
    for (int i = 0; i < out.z; ++i) zs[std::size_t(i)] = region.keptCoordinate(lo.z, hi.z, i);
    const std::int64_t D = l.dims, W = l.size.x, H = l.size.y, Z = l.size.z, ts = l.type.size;
    const bool contiguousX = region.downsample == 1; // xs = lo.x … hi.x − 1
    std::vector<float> values(std::size_t(out.voxels() * D));
    std::vector<float> run(std::size_t(contiguousX ? out.x : 0));
    const unsigned char* base = file->data() + l.offset;
    const std::uint64_t sliceBytes = std::uint64_t(W * H) * std::uint64_t(l.componentsLast ? 1 : D) * std::uint64_t(ts);
    std::int64_t o = 0; // the first output voxel of the current row
    for (int iz = 0; iz < out.z; ++iz) {
        const std::int64_t z = zs[std::size_t(iz)];
        for (int iy = 0; iy < out.y; ++iy, o += out.x) {
            const std::int64_t y = ys[std::size_t(iy)];
            float* dst = values.data() + o * D;
            if (!l.componentsLast) {
                const unsigned char* row = base + std::uint64_t((z * H + y) * W) * std::uint64_t(D * ts);
                if (contiguousX) {
                    decodeToFloat(l.type, l.bigEndian, row + std::uint64_t(lo.x * D * ts), std::size_t(out.x * D), dst);
                } else {
                    for (int ix = 0; ix < out.x; ++ix)
                        decodeToFloat(l.type, l.bigEndian, row + std::uint64_t(xs[std::size_t(ix)] * D * ts), std::size_t(D),
                                      dst + ix * D);
                }
            } else {
                for (std::int64_t k = 0; k < D; ++k) {
                    const unsigned char* row = base + std::uint64_t(((k * Z + z) * H + y) * W) * std::uint64_t(ts);
                    if (contiguousX) {
                        decodeToFloat(l.type, l.bigEndian, row + std::uint64_t(lo.x * ts), std::size_t(out.x), run.data());
                        for (int ix = 0; ix < out.x; ++ix) dst[ix * D + k] = run[std::size_t(ix)];
                    } else {
                        for (int ix = 0; ix < out.x; ++ix)
                            decodeToFloat(l.type, l.bigEndian, row + std::uint64_t(xs[std::size_t(ix)] * ts), 1, dst + ix * D + k);
                    }
                }
            }
        }
        if (!l.componentsLast) {
            file->dropResident(l.offset + std::uint64_t(z) * sliceBytes, sliceBytes);
        } else {
            for (std::int64_t k = 0; k < D; ++k) file->dropResident(l.offset + std::uint64_t(k * Z + z) * sliceBytes, sliceBytes);
        }
    }
    return regionVolume(l, region, out, std::move(values));
}

} // namespace mvr::io
