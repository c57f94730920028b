#pragma once
// A region of interest and a reduction factor of a volume (a scene's "region", `mvr render --roi
// --downsample`): the box [min, max) in voxels of the volume as read, and every f-th voxel of it.
//
// Reduction keeps one voxel of each f×f×f block — the one nearest the block's centre — with its own
// values, mask bit and embedding point, instead of averaging the block: the embedding gives one 2-D
// point per voxel, so an averaged voxel would have values no embedding point belongs to, and the
// TF classification and the full-data neighbour search would disagree about it. The result is the
// volume a coarser pyramid level sampled at those voxels would be; spacing grows by f and the
// origin moves to the first kept voxel's position.
#include "core/Embedding.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mvr {

struct VolumeRegion {
    static constexpr int kMaxDownsample = 64;

    glm::ivec3 min{0, 0, 0};
    glm::ivec3 max{-1, -1, -1}; // exclusive; -1 on an axis = to the volume's end
    int downsample = 1;         // keep every f-th voxel per axis, f in [1, kMaxDownsample]

    // The whole volume at full resolution (nothing to do).
    bool whole() const { return min == glm::ivec3(0) && max == glm::ivec3(-1) && downsample == 1; }
    bool operator==(const VolumeRegion&) const = default;

    // The box resolved against a volume of size `full` (max -1 → the extent). Throws InputError
    // naming `source` and the field ("volume.region.min", ".max", ".downsample") when the box
    // is empty, reversed or outside the volume, or f is out of range.
    void resolve(VolumeSize full, glm::ivec3& lo, glm::ivec3& hi, const std::string& source) const;
    // The size of the result for a volume of size `full` (validated as resolve does).
    VolumeSize resultSize(VolumeSize full, const std::string& source) const;
    // The source voxel index of each result voxel, x fastest (validated as resolve does).
    std::vector<std::int64_t> sourceVoxels(VolumeSize full, const std::string& source) const;
    // The source coordinate of result voxel b along an axis resolved to [lo, hi): the voxel of
    // block b nearest the block's centre, clamped into the (possibly shorter) last block.
    int keptCoordinate(int lo, int hi, int b) const;
};

// "x0:x1,y0:y1,z0:z1" (half-open voxel ranges; an empty bound = the volume's start or end, e.g.
// ":,:,10:20"). Throws InputError naming `source` and "--roi".
VolumeRegion parseRoiText(const std::string& text, const std::string& source);
std::string roiText(const VolumeRegion& r);

// The region of `v`: values, mask, spacing, origin and names (validated; throws InputError).
Volume extractRegion(const Volume& v, const VolumeRegion& r);
// The mask bits of the region's voxels (a mask of `full`'s voxels; empty stays empty).
std::vector<std::uint8_t> extractRegion(const std::vector<std::uint8_t>& mask, VolumeSize full, const VolumeRegion& r,
                                        const std::string& source);
// The embedding points of the region's voxels, in the result's voxel order.
Embedding extractRegion(const Embedding& e, VolumeSize full, const VolumeRegion& r, const std::string& source);

} // namespace mvr
