#pragma once
// Empty-space skipping tables (docs/architecture.md, "Derived resources"). A brick is B³ voxels;
// it is "occupied" when any sample inside it could be visible. Every test is conservative: the
// footprint of a brick is the brick dilated by one voxel (the reach of trilinear interpolation),
// so skipping never changes the image (checked against the oracle, which does not skip).
#include "core/Embedding.h"
#include "core/TfTextures.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace mvr {

struct BrickGrid {
    int brickSize = 8;
    glm::ivec3 bricks{0};
    std::vector<std::uint8_t> occupied; // x fastest
    std::int64_t count() const { return std::int64_t(bricks.x) * bricks.y * bricks.z; }
    std::int64_t occupiedCount() const;
};

glm::ivec3 brickCount(VolumeSize s, int brickSize);

// Occupancy from per-voxel premultiplied colours (4 floats/voxel): any alpha > 0 in the footprint.
BrickGrid occupancyFromColorVolume(VolumeSize s, const std::vector<float>& rgba, int brickSize = 8);

// The same grid without the colour volume: a voxel's premultiplied alpha is the colour-TF texel's
// alpha at its embedding position (premultipliedColorVoxels), 0 when masked, so this equals
// occupancyFromColorVolume(s, premultipliedColorVolume(v, e, tf)) and needs no per-voxel table.
BrickGrid occupancyFromColorTf(const Volume& v, const Embedding& e, const ColorTfImage& tf, int brickSize = 8);

// Per-brick bounding boxes (normalised embedding units) of the unmasked voxels in each footprint.
struct BrickEmbeddingBounds {
    int brickSize = 8;
    glm::ivec3 bricks{0};
    std::vector<float> box; // 4 per brick: uMin, vMin, uMax, vMax; uMin > uMax = no unmasked voxel
};
BrickEmbeddingBounds brickEmbeddingBounds(const Volume& v, const Embedding& e, int brickSize = 8);

// Summed-area table of "alpha > 0" over a colour-TF image, for O(1) rectangle queries.
struct TfVisibility {
    int size = 0;
    std::vector<std::int32_t> sat; // (size+1)², sat[r][x] = count of visible texels in [0,x)×[0,r)
    std::uint64_t hash = 0;        // of the visibility mask, to skip rebuilds when only colours changed
    // Could a bilinear lookup anywhere in [u0,u1]×[v0,v1] see a visible texel?
    bool anyVisible(float u0, float v0, float u1, float v1) const;
};
TfVisibility tfVisibility(const ColorTfImage& tf);

BrickGrid occupancyFromEmbedding(const BrickEmbeddingBounds& b, const TfVisibility& vis);

} // namespace mvr
