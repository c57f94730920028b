#pragma once
// The renderer's GPU tables. Each `update` rebuilds only when one of its inputs changed.
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "core/derived/BrickOccupancy.h"
#include "render/GpuTable.h"

#include <memory>

namespace mvr {

// 512² RGBA32F colour TF (LINEAR), uploaded premultiplied (shaders: lookupColorTf). Keeps the
// CPU image (straight colour) for the tables derived from it.
class ColorTfTable : public GpuTable {
public:
    ColorTfTable() : GpuTable("color-tf") {}
    void update(const TransferFunction& tf);
    const ColorTfImage& image() const { return image_; }
    Revision revision() const { return revision_; }
private:
    ColorTfImage image_;
    Revision revision_ = 0;
};

// Premultiplied per-voxel colours (RGBA32F, LINEAR) for `nn` and `preclass`. Filled and uploaded
// slab by slab (the volume tables below too): no CPU copy of the table is kept.
class ColorVolumeTable : public GpuTable {
public:
    ColorVolumeTable() : GpuTable("color-volume") {}
    // Returns true when rebuilt.
    bool update(const Volume& v, const Embedding& e, const ColorTfTable& tf);
};

// (u·o, v·o, o) per voxel (RGBA32F, LINEAR) for `embedded`.
class EmbeddingVolumeTable : public GpuTable {
public:
    EmbeddingVolumeTable() : GpuTable("embedding-volume") {}
    void update(const Volume& v, const Embedding& e);
};

// One data channel with its mask weight (RG32F = x·o, o; LINEAR; core's channelVolume) for `mip`
// and the benchmark baseline.
class ChannelVolumeTable : public GpuTable {
public:
    ChannelVolumeTable() : GpuTable("channel-volume") {}
    void update(const Volume& v, int channel);
};

// 256×1 RGBA ramp for the benchmark's 1-D TF baseline.
class RampTable : public GpuTable {
public:
    RampTable() : GpuTable("ramp") {}
    void update();
};

// Brick occupancy (R8UI, NEAREST). From the colour volume's alphas (nn, preclass; computed from the
// colour TF at each voxel's embedding position, the values the colour volume holds) or from per-brick
// embedding bounds against the TF's visibility (embedded); the latter rebuilds only when the
// visible set of the TF changed, not on a pure colour edit.
class OccupancyTable : public GpuTable {
public:
    OccupancyTable() : GpuTable("occupancy") {}
    // `colorsBuild` names the colour volume's build (its builds()) the grid belongs to.
    void updateFromColorVolume(const Volume& v, const Embedding& e, const ColorTfTable& tf, Revision colorsBuild);
    void updateFromEmbedding(const Volume& v, const Embedding& e, const ColorTfTable& tf);
    const BrickGrid& grid() const { return grid_; }
    int boundsBuilds() const { return boundsBuilds_; }
private:
    void upload();
    BrickGrid grid_;
    BrickEmbeddingBounds bounds_;
    InputKey boundsKey_{};
    int boundsBuilds_ = 0;
    Revision visRevision_ = 0;
    std::uint64_t visHash_ = 0;
};

} // namespace mvr
