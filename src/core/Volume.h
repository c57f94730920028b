#pragma once
// A W×H×Z grid with D float32 values per voxel, x fastest: value(v, k) = values[v·D + k],
// v = x + y·W + z·W·H. World space of the renderer is voxel units: voxel i spans [i, i+1].
#include "core/Revision.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace mvr {

struct VolumeSize {
    int x = 0, y = 0, z = 0;
    std::int64_t voxels() const { return std::int64_t(x) * y * z; }
    bool operator==(const VolumeSize&) const = default;
};

struct ValueRange {
    float min = 0.f, max = 0.f;
};

// Volume::values(): a span of const float that compares by value with another or with a vector.
class ValueSpan : public std::span<const float> {
public:
    using std::span<const float>::span;
    ValueSpan(std::span<const float> s) : std::span<const float>(s) {}
    friend bool operator==(ValueSpan a, ValueSpan b) { return std::equal(a.begin(), a.end(), b.begin(), b.end()); }
    friend bool operator==(ValueSpan a, const std::vector<float>& b) {
        return std::equal(a.begin(), a.end(), b.begin(), b.end());
    }
};

// Where a volume's values live: an owned vector, or a read-only memory mapping of the file they
// were read from (io::MappedFile, core/io/MappedVolume.cpp). Shared by every copy of the Volume, so
// the mapping outlives every user. A mapping's pages are file-backed: dropResident gives pages back
// (they are read again from the file when touched), an owned vector ignores it.
class VolumeStorage {
public:
    virtual ~VolumeStorage() = default;
    virtual const float* data() const = 0;
    virtual std::size_t size() const = 0;
    virtual bool mapped() const { return false; }
    // A hint: values [first, first + count) are not needed in RAM now.
    virtual void dropResident(std::size_t /*first*/, std::size_t /*count*/) const {}
    // Storage that owns `values` (also what core/Embedding keeps its owned positions in).
    static std::shared_ptr<const VolumeStorage> owning(std::vector<float> values);
};

class Volume {
public:
    // Largest accepted values; bigger requests are input errors, not allocations.
    static constexpr int kMaxExtent = 1 << 15;       // per axis
    static constexpr int kMaxDims = 4096;            // values per voxel
    static constexpr std::int64_t kMaxValues = std::int64_t(1) << 34; // W·H·Z·D (64 GiB of float)

    Volume() = default;
    // Throws InputError (naming `source`) for a bad size, values.size() != W·H·Z·D, or NaN/Inf values.
    Volume(VolumeSize size, int dims, std::vector<float> values, std::string source = "<memory>");
    // The same over storage of any kind (a mapped file); validated in chunks, each chunk's pages
    // given back (dropResident) once checked, so validating a mapping does not make it resident.
    Volume(VolumeSize size, int dims, std::shared_ptr<const VolumeStorage> storage, std::string source);

    // Validates W, H, Z, D against the limits and for overflow of W·H·Z·D; returns W·H·Z·D.
    static std::int64_t checkedValueCount(VolumeSize size, std::int64_t dims, const std::string& source);

    const VolumeSize& size() const { return size_; }
    int width() const { return size_.x; }
    int height() const { return size_.y; }
    int depth() const { return size_.z; }
    int dims() const { return dims_; }
    std::int64_t voxelCount() const { return size_.voxels(); }
    bool empty() const { return dims_ == 0; }

    ValueSpan values() const { return ValueSpan(data_, count_); }
    const float* voxel(std::int64_t v) const { return data_ + v * dims_; }
    std::int64_t index(int x, int y, int z) const { return x + std::int64_t(size_.x) * (y + std::int64_t(size_.y) * z); }
    float at(int x, int y, int z, int k) const { return data_[std::size_t(index(x, y, z) * dims_ + k)]; }
    // True when the values are a read-only mapping of the file (not a copy in RAM).
    bool mappedValues() const { return storage_ && storage_->mapped(); }
    // A hint that the values of voxels [first, first + count) are not needed in RAM now (a mapped
    // volume's pages leave the process until read again); nothing for owned values.
    void dropResidentValues(std::int64_t firstVoxel, std::int64_t voxels) const;
    ValueRange range(int k) const { return ranges_.at(std::size_t(k)); }
    // The range over the unmasked voxels only (what is rendered; MIP normalises by it): equal to
    // range(k) without a mask, and range(k) too when every voxel is masked. Updated by setMask.
    ValueRange unmaskedRange(int k) const { return unmaskedRanges_.at(std::size_t(k)); }

    // Physical voxel spacing and origin (metadata; rendering works in voxel units).
    const glm::dvec3& spacing() const { return spacing_; }
    const glm::dvec3& origin() const { return origin_; }
    void setSpacing(const glm::dvec3& s);
    void setOrigin(const glm::dvec3& o);

    // One name per dimension, or none. Names default to "dim<k>".
    const std::vector<std::string>& dimensionNames() const { return names_; }
    std::string dimensionName(int k) const;
    void setDimensionNames(std::vector<std::string> names);

    // Optional mask: 1 = background/excluded (rendered as air, never searched). Empty = none.
    const std::vector<std::uint8_t>& mask() const { return mask_; }
    bool hasMask() const { return !mask_.empty(); }
    bool masked(std::int64_t v) const { return !mask_.empty() && mask_[std::size_t(v)] != 0; }
    void setMask(std::vector<std::uint8_t> mask, const std::string& source = "<memory>");
    std::int64_t maskedCount() const { return maskedCount_; } // counted once, by setMask

    const std::string& source() const { return source_; }
    Revision revision() const { return revision_; }

private:
    void validate(); // the size, NaN/Inf and the ranges, in chunks (dropResident after each)
    VolumeSize size_;
    int dims_ = 0;
    std::shared_ptr<const VolumeStorage> storage_;
    const float* data_ = nullptr;
    std::size_t count_ = 0;
    std::vector<ValueRange> ranges_, unmaskedRanges_;
    glm::dvec3 spacing_{1.0}, origin_{0.0};
    std::vector<std::string> names_;
    std::vector<std::uint8_t> mask_;
    std::int64_t maskedCount_ = 0;
    std::string source_;
    Revision revision_ = nextRevision();
};

} // namespace mvr
