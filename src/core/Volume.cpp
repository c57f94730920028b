#include "core/Volume.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mvr {

std::int64_t Volume::checkedValueCount(VolumeSize size, std::int64_t dims, const std::string& source) {
    auto axis = [&](int n, const char* name) {
        if (n < 1 || n > kMaxExtent)
            throw InputError(source, name, "an extent in [1, " + std::to_string(kMaxExtent) + "]", std::to_string(n));
    };
    axis(size.x, "size.x");
    axis(size.y, "size.y");
    axis(size.z, "size.z");
    if (dims < 1 || dims > kMaxDims)
        throw InputError(source, "dims", "a value count per voxel in [1, " + std::to_string(kMaxDims) + "]",
                         std::to_string(dims));
    // Each factor is < 2^15 and dims < 2^13, so the product fits in int64 without overflow.
    const std::int64_t n = size.voxels() * dims;
    if (n > kMaxValues)
        throw InputError(source, "size", "W·H·Z·D ≤ " + std::to_string(kMaxValues) + " values",
                         std::to_string(n) + " values");
    return n;
}

namespace {
class OwnedValues final : public VolumeStorage {
public:
    explicit OwnedValues(std::vector<float> v) : v_(std::move(v)) {}
    const float* data() const override { return v_.data(); }
    std::size_t size() const override { return v_.size(); }

private:
    std::vector<float> v_;
};

// Validation and range passes walk the values in chunks of this many voxels' worth of bytes and
// give a mapping's pages back after each, so a pass holds one chunk of a mapped file, not all of it.
constexpr std::int64_t kChunkBytes = std::int64_t(32) << 20;
} // namespace

std::shared_ptr<const VolumeStorage> VolumeStorage::owning(std::vector<float> values) {
    return std::make_shared<OwnedValues>(std::move(values));
}

Volume::Volume(VolumeSize size, int dims, std::vector<float> values, std::string source)
    : Volume(size, dims, std::make_shared<OwnedValues>(std::move(values)), std::move(source)) {}

Volume::Volume(VolumeSize size, int dims, std::shared_ptr<const VolumeStorage> storage, std::string source)
    : size_(size), dims_(dims), storage_(std::move(storage)), source_(std::move(source)) {
    if (!storage_) throw std::invalid_argument(source_ + ": Volume without storage");
    data_ = storage_->data();
    count_ = storage_->size();
    validate();
}

void Volume::validate() {
    const std::int64_t n = checkedValueCount(size_, dims_, source_);
    if (std::int64_t(count_) != n)
        throw InputError(source_, "values", std::to_string(n) + " values (W·H·Z·D)", std::to_string(count_));
    ranges_.assign(std::size_t(dims_), ValueRange{std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()});
    const std::int64_t voxels = size_.voxels();
    const std::int64_t chunk = std::max<std::int64_t>(1, kChunkBytes / (std::int64_t(dims_) * 4));
    for (std::int64_t v0 = 0; v0 < voxels; v0 += chunk) {
        const std::int64_t v1 = std::min(voxels, v0 + chunk);
        for (std::int64_t v = v0; v < v1; ++v) {
            const float* p = voxel(v);
            for (int k = 0; k < dims_; ++k) {
                const float x = p[k];
                if (!std::isfinite(x)) {
                    const std::int64_t xx = v % size_.x, yy = (v / size_.x) % size_.y, zz = v / (std::int64_t(size_.x) * size_.y);
                    throw InputError(source_, "values", "finite values",
                                     std::string(std::isnan(x) ? "NaN" : "Inf") + " at voxel (" + std::to_string(xx) + "," +
                                         std::to_string(yy) + "," + std::to_string(zz) + ") dimension " + std::to_string(k));
                }
                ranges_[std::size_t(k)].min = std::min(ranges_[std::size_t(k)].min, x);
                ranges_[std::size_t(k)].max = std::max(ranges_[std::size_t(k)].max, x);
            }
        }
        dropResidentValues(v0, v1 - v0);
    }
    unmaskedRanges_ = ranges_;
}

void Volume::dropResidentValues(std::int64_t firstVoxel, std::int64_t voxels) const {
    if (storage_ && storage_->mapped() && voxels > 0)
        storage_->dropResident(std::size_t(firstVoxel * dims_), std::size_t(voxels * dims_));
}

void Volume::setSpacing(const glm::dvec3& s) {
    for (int i = 0; i < 3; ++i)
        if (!(std::isfinite(s[i]) && s[i] > 0.0))
            throw InputError(source_, "spacing", "finite positive spacing", std::to_string(s[i]));
    spacing_ = s;
    revision_ = nextRevision();
}

void Volume::setOrigin(const glm::dvec3& o) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(o[i])) throw InputError(source_, "origin", "a finite origin", std::to_string(o[i]));
    origin_ = o;
    revision_ = nextRevision();
}

std::string Volume::dimensionName(int k) const {
    if (k >= 0 && std::size_t(k) < names_.size() && !names_[std::size_t(k)].empty()) return names_[std::size_t(k)];
    return "dim" + std::to_string(k);
}

void Volume::setDimensionNames(std::vector<std::string> names) {
    if (!names.empty() && int(names.size()) != dims_)
        throw InputError(source_, "dim_names", std::to_string(dims_) + " names (one per dimension)",
                         std::to_string(names.size()));
    names_ = std::move(names);
}

void Volume::setMask(std::vector<std::uint8_t> mask, const std::string& source) {
    if (!mask.empty() && std::int64_t(mask.size()) != voxelCount())
        throw InputError(source, "mask", std::to_string(voxelCount()) + " mask entries (one per voxel)",
                         std::to_string(mask.size()));
    std::int64_t n = 0;
    for (auto& m : mask) {
        m = m ? 1 : 0;
        n += m;
    }
    mask_ = std::move(mask);
    maskedCount_ = n;
    unmaskedRanges_ = ranges_;
    if (n > 0 && n < voxelCount()) {
        unmaskedRanges_.assign(std::size_t(dims_),
                               ValueRange{std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()});
        const std::int64_t voxels = voxelCount();
        const std::int64_t chunk = std::max<std::int64_t>(1, kChunkBytes / (std::int64_t(dims_) * 4));
        for (std::int64_t v0 = 0; v0 < voxels; v0 += chunk) {
            const std::int64_t v1 = std::min(voxels, v0 + chunk);
            for (std::int64_t v = v0; v < v1; ++v) {
                if (mask_[std::size_t(v)]) continue;
                const float* p = voxel(v);
                for (int k = 0; k < dims_; ++k) {
                    unmaskedRanges_[std::size_t(k)].min = std::min(unmaskedRanges_[std::size_t(k)].min, p[k]);
                    unmaskedRanges_[std::size_t(k)].max = std::max(unmaskedRanges_[std::size_t(k)].max, p[k]);
                }
            }
            dropResidentValues(v0, v1 - v0);
        }
    }
    revision_ = nextRevision();
}

} // namespace mvr
