#pragma once
// The normalised embedding position a neighbour label stands for. Index labels are the
// representatives of groups of voxels with identical D-vectors (ann::VoxelIndexSource); the voxels
// of a group are indistinguishable in data space, so a neighbour "is" all of them and its position
// is the mean of their normalised positions. Without duplicates this is the voxel's own position.
// Stored per voxel (every member of a group holds the group's mean), so the corner voxels of a
// sample can be looked up the same way as search results.
#include "ann/VoxelIndexSource.h"
#include "core/Embedding.h"
#include "core/Volume.h"

#include <glm/vec2.hpp>

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class LabelPositions {
public:
    LabelPositions() = default;
    // Throws InputError if the embedding does not have one point per voxel.
    LabelPositions(const Volume& volume, const Embedding& embedding, const ann::VoxelIndexSource& source);

    glm::dvec2 at(std::int64_t voxel) const {
        const float* p = xy_.data() + 2 * voxel;
        return {p[0], p[1]};
    }
    std::int64_t size() const { return std::int64_t(xy_.size() / 2); }
    bool empty() const { return xy_.empty(); }

private:
    std::vector<float> xy_;
};

} // namespace mvr::pipeline
