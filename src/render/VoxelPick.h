#pragma once
// The hover read-out of the 3-D view: which voxel a pixel shows, its strongest data channels and
// its TF region. CPU only (no GL), from the same ray geometry as the renderers (core/RayGeometry.h).
//
// The voxel hit by pixel (px, py) is the first voxel along Camera::pixelRay, inside the clip box,
// that the mode draws as non-transparent: unmasked and, in every mode but mip, with a TF colour
// of alpha > 0 at its own embedding position (TransferFunction::colorAt: what nn shows for it;
// the interpolating modes blend neighbours, the material modes show its region's surfaces). The
// mip mode draws every unmasked voxel. The voxels along the ray are visited in the order the
// ray enters them (a 3-D DDA from the clip box entry to its exit).
//
// Its top channels: the dimensions ranked by where the voxel's value lies in that channel's range
// over the unmasked voxels (Volume::unmaskedRange: (v − min)/(max − min), 0 for a constant
// channel), the largest first. Its region: the last TF region containing its embedding position
// (the one drawn on top, TransferFunction::materialAt), or none.
#include "core/Camera.h"
#include "core/Scene.h"

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <vector>

namespace mvr {

struct PickedChannel {
    int dim = 0;
    std::string name;
    float value = 0.f;
    double rank = 0.0; // (value − min)/(max − min) over the unmasked voxels
};

struct VoxelPick {
    glm::ivec3 voxel{0};
    std::vector<PickedChannel> top; // at most `topCount`, largest rank first (ties: lower dim first)
    int region = -1;                // index into the TF's regions, −1 = none
    std::string regionName;         // the region's name, or "region <i+1>" for an unnamed one
};

// Nothing when the ray misses the clip box or meets no drawn voxel, or the scene has no volume or
// embedding.
std::optional<VoxelPick> pickVoxel(const Scene& s, const Camera& camera, int width, int height, int px, int py,
                                   int topCount = 3);

// "voxel (x, y, z) · region <name> · <name> 0.93 (1.00), <name> 0.71 (0.84), …": each top
// channel's value and, in brackets, its rank. One line.
std::string pickText(const VoxelPick& p);

// The voxels a ray visits inside the box [lo, hi] (voxel units), in order, clamped to `size`: the
// traversal pickVoxel uses, exposed for its tests.
std::vector<glm::ivec3> rayVoxels(const Ray& ray, const glm::dvec3& lo, const glm::dvec3& hi, const glm::ivec3& size);

} // namespace mvr
