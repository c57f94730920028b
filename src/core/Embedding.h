#pragma once
// N×2 embedding positions, one per voxel (point index = voxel index). The transfer function
// lives in normalised embedding coordinates [0,1]²: u = (x − min_x)/(max_x − min_x), same for y,
// with the true minimum and maximum of each axis (docs/decisions.md D6). A constant axis maps to 0.5.
#include "core/Revision.h"

#include <glm/vec2.hpp>

#include <cstdint>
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
    // The same, normalised in the frame of `frame` (another embedding's bounds) instead of its own:
    // a part of an embedding (a region of interest's points) keeps the TF's meaning. Throws
    // InputError as above, and for a point outside `frame`.
    Embedding(std::vector<float> xy, const EmbeddingBounds& frame, std::string source);

    std::int64_t size() const { return std::int64_t(xy_.size() / 2); }
    bool empty() const { return xy_.empty(); }
    glm::vec2 at(std::int64_t i) const { return {xy_[std::size_t(2 * i)], xy_[std::size_t(2 * i + 1)]}; }
    const std::vector<float>& raw() const { return xy_; }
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
    std::vector<float> xy_;
    EmbeddingBounds bounds_;
    double scaleX_ = 0, scaleY_ = 0; // 1/(max − min), 0 for a constant axis
    std::string source_;
    Revision revision_ = nextRevision();
};

} // namespace mvr
