#pragma once
// The D-dim data on the GPU for the full-data sample collector (docs/decisions.md D4): channels
// 0 … D−1 = the voxel's values premultiplied by its weight o (0 masked, 1 otherwise), channel D =
// o, four channels per RGBA32F brick of W×H×Z texels; bricks laid out on a grid within the
// queried GL_MAX_3D_TEXTURE_SIZE (never an assumed constant). Bricks have no guard voxels: the
// collector clamps positions to [½, size − ½] inside a brick, which keeps the trilinear footprint
// inside it and equals CLAMP_TO_EDGE of a texture of its own (see shaders/modes/full_collect.comp).
#include "core/Volume.h"
#include "render/GpuTable.h"
#include "render/gl/GlLimits.h"

#include <glm/vec3.hpp>

namespace mvr {

struct AtlasLayout {
    int bricks = 0;              // ⌈(D + 1)/4⌉
    glm::ivec3 grid{0};          // bricks per axis
    glm::ivec3 size{0};          // texels per axis
    // Throws InputError when the bricks cannot be laid out within `max3D`.
    static AtlasLayout plan(VolumeSize volume, int dims, std::int64_t max3D);
};

class FullDataAtlas : public GpuTable {
public:
    FullDataAtlas() : GpuTable("full-data-atlas") {}
    void update(const Volume& v, const gl::GlLimits& limits);
    const AtlasLayout& layout() const { return layout_; }
    int dims() const { return dims_; }
    VolumeSize volumeSize() const { return size_; }

private:
    AtlasLayout layout_;
    int dims_ = 0;
    VolumeSize size_;
};

} // namespace mvr
