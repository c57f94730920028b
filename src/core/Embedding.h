#pragma once
// N×2 embedding positions, one per voxel (point index = voxel index). The transfer function
// lives in normalised embedding coordinates [0,1]²: u = (x − min_x)/(max_x − min_x), same for y,
// with the true minimum and maximum of each axis (docs/decisions.md D6). A constant axis maps to 0.5.
// The positions are owned, or a read-only mapping of the file they were read from (a float32
// .npy / .f32 file, core/io/EmbeddingIO.cpp), shared by every copy as a Volume's values are.
#include "core/Revision.h"
#include "core/Volume.h" // ValueSpan, VolumeStorage

#include <glm/vec2.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mvr {

struct EmbeddingBounds {
    double minX = 0, maxX = 0, minY = 0, maxY = 0;
};

class Embedding {
public:
    Embedding() = default;
    // xy holds N interleaved (x, y) pairs. Throws InputError naming `source` for an odd length,
    // N = 0, or a NaN/Inf coordinate (with its index).
    explicit Embedding(std::vector<float> xy, std::string source = "<memory>");
    // The same over storage of any kind (a mapped file): validated in chunks, each chunk's pages
    // given back (VolumeStorage::dropResident) once checked, so validating does not make it resident.
    Embedding(std::shared_ptr<const VolumeStorage> xy, std::string source);
    // The same, normalised in the frame of `frame` (another embedding's bounds) instead of its own:
    // a part of an embedding (a region of interest's points) keeps the TF's meaning. Throws
    // InputError as above, and for a point outside `frame`.
    Embedding(std::vector<float> xy, const EmbeddingBounds& frame, std::string source);

    std::int64_t size() const { return std::int64_t(count_ / 2); }
    bool empty() const { return count_ == 0; }
    glm::vec2 at(std::int64_t i) const { return {data_[std::size_t(2 * i)], data_[std::size_t(2 * i + 1)]}; }
    // The interleaved (x, y) pairs (a view of the storage; compares by value with a vector).
    ValueSpan raw() const { return ValueSpan(data_, count_); }
    std::vector<float> rawCopy() const { return std::vector<float>(data_, data_ + count_); }
    // True when the positions are a read-only mapping of the file (not a copy in RAM).
    bool mappedPositions() const { return storage_ && storage_->mapped(); }
    const EmbeddingBounds& bounds() const { return bounds_; }

    // Normalised position in [0,1]², computed in double as (p − min) · (1 / (max − min)): the
    // minimum maps to 0 exactly, the maximum to 1 or one ulp below it (never above; as float it is 1).
    glm::dvec2 normalized(std::int64_t i) const;
    // All normalised positions, interleaved, as float.
    std::vector<float> normalizedAll() const;

    // Throws InputError unless size() == voxels (the embedding must have one point per voxel).
    void requireSize(std::int64_t voxels, const std::string& what = "voxels") const;

    const std::string& source() const { return source_; }
    Revision revision() const { return revision_; }

private:
    void validate(); // N, NaN/Inf and the bounds, in chunks (dropResident after each)
    std::shared_ptr<const VolumeStorage> storage_;
    const float* data_ = nullptr;
    std::size_t count_ = 0;
    EmbeddingBounds bounds_;
    double scaleX_ = 0, scaleY_ = 0; // 1/(max − min), 0 for a constant axis
    std::string source_;
    Revision revision_ = nextRevision();
};

} // namespace mvr
