#include "render/VolumeTables.h"

#include "core/derived/VoxelTables.h"
#include "render/gl/GlError.h"

#include <algorithm>
#include <vector>

namespace mvr {

namespace {
gl::Texture makeVolumeTexture(GLenum format, VolumeSize s, GLenum filter) {
    gl::Texture t = gl::Texture::create3D(format, s.x, s.y, s.z);
    t.setFilter(filter, filter);
    t.setWrap(GL_CLAMP_TO_EDGE);
    return t;
}

// Fills and uploads a per-voxel float table into `t` (already sized to s) a slab of z slices at a
// time: fill(first, count, out) writes `floatsPerVoxel` floats for each of the voxels
// [first, first + count). A slab holds at most kSlabBytes (at least one slice), so the CPU holds a
// slab, not a second whole table next to the texture (with a software GL the texture itself lives
// in this process).
template <typename Fill>
void uploadInSlabs(gl::Texture& t, VolumeSize s, int floatsPerVoxel, GLenum format, Fill&& fill) {
    constexpr std::int64_t kSlabBytes = std::int64_t(8) << 20;
    const std::int64_t slice = std::int64_t(s.x) * s.y;
    const std::int64_t sliceBytes = slice * floatsPerVoxel * std::int64_t(sizeof(float));
    const int slabSlices = int(std::clamp<std::int64_t>(kSlabBytes / std::max<std::int64_t>(sliceBytes, 1), 1, s.z));
    std::vector<float> slab(std::size_t(slice * slabSlices * floatsPerVoxel));
    for (int z0 = 0; z0 < s.z; z0 += slabSlices) {
        const int nz = std::min(slabSlices, s.z - z0);
        fill(slice * z0, slice * nz, slab.data());
        t.uploadRegion(0, 0, z0, s.x, s.y, nz, format, GL_FLOAT, slab.data());
    }
}
} // namespace

void ColorTfTable::update(const TransferFunction& tf) {
    if (!needsBuild({tf.colorRevision(), 0, 0, 0})) return;
    image_ = rasterizeColorTf(tf);
    revision_ = nextRevision();
    if (!texture_) {
        texture_ = gl::Texture::create2D(GL_RGBA32F, image_.size, image_.size);
        texture_.setFilter(GL_LINEAR, GL_LINEAR);
        texture_.setWrap(GL_CLAMP_TO_EDGE);
    }
    // Premultiplied on the GPU: bilinear filtering of straight colour would darken the edge of a
    // region towards an empty (black, α 0) texel (docs/decisions.md D16); lookupColorTf divides again.
    std::vector<Rgba> premultiplied(image_.texels);
    for (Rgba& c : premultiplied) c = {c.r * c.a, c.g * c.a, c.b * c.a, c.a};
    texture_.upload(GL_RGBA, GL_FLOAT, premultiplied.data());
}

bool ColorVolumeTable::update(const Volume& v, const Embedding& e, const ColorTfTable& tf) {
    if (!needsBuild({v.revision(), e.revision(), tf.revision(), 0})) return false;
    texture_ = makeVolumeTexture(GL_RGBA32F, v.size(), GL_LINEAR);
    uploadInSlabs(texture_, v.size(), 4, GL_RGBA, [&](std::int64_t first, std::int64_t count, float* out) {
        premultipliedColorVoxels(v, e, tf.image(), first, count, out);
    });
    return true;
}

void EmbeddingVolumeTable::update(const Volume& v, const Embedding& e) {
    if (!needsBuild({v.revision(), e.revision(), 0, 0})) return;
    texture_ = makeVolumeTexture(GL_RGBA32F, v.size(), GL_LINEAR);
    uploadInSlabs(texture_, v.size(), 4, GL_RGBA, [&](std::int64_t first, std::int64_t count, float* out) {
        embeddingVoxels(v, e, first, count, out);
    });
}

void ChannelVolumeTable::update(const Volume& v, int channel) {
    if (!needsBuild({v.revision(), std::uint64_t(channel), 0, 0})) return;
    texture_ = makeVolumeTexture(GL_RG32F, v.size(), GL_LINEAR);
    uploadInSlabs(texture_, v.size(), 2, GL_RG, [&](std::int64_t first, std::int64_t count, float* out) {
        channelVoxels(v, channel, first, count, out);
        // The slab is in the texture: a mapped volume's pages leave RAM until read again (the
        // mode keeps no CPU copy of the D-dim data; Volume::dropResidentValues).
        v.dropResidentValues(first, count);
    });
}

void RampTable::update() {
    if (!needsBuild({1, 0, 0, 0})) return;
    std::vector<float> ramp(256 * 4);
    for (int i = 0; i < 256; ++i) {
        const float x = float(i) / 255.f;
        ramp[std::size_t(4 * i)] = x;
        ramp[std::size_t(4 * i + 1)] = x;
        ramp[std::size_t(4 * i + 2)] = x;
        ramp[std::size_t(4 * i + 3)] = x < 0.1f ? 0.f : 0.05f * x;
    }
    texture_ = gl::Texture::create2D(GL_RGBA32F, 256, 1);
    texture_.setFilter(GL_LINEAR, GL_LINEAR);
    texture_.setWrap(GL_CLAMP_TO_EDGE);
    texture_.upload(GL_RGBA, GL_FLOAT, ramp.data());
}

void OccupancyTable::upload() {
    texture_ = gl::Texture::create3D(GL_R8UI, grid_.bricks.x, grid_.bricks.y, grid_.bricks.z);
    texture_.setFilter(GL_NEAREST, GL_NEAREST);
    texture_.setWrap(GL_CLAMP_TO_EDGE);
    texture_.upload(GL_RED_INTEGER, GL_UNSIGNED_BYTE, grid_.occupied.data());
}

void OccupancyTable::updateFromColorVolume(const Volume& v, const Embedding& e, const ColorTfTable& tf,
                                           Revision colorsBuild) {
    if (!needsBuild({v.revision(), colorsBuild, 1, 0})) return;
    grid_ = occupancyFromColorTf(v, e, tf.image());
    upload();
}

void OccupancyTable::updateFromEmbedding(const Volume& v, const Embedding& e, const ColorTfTable& tf) {
    const InputKey bk{v.revision(), e.revision(), 0, 0};
    const bool newBounds = bk != boundsKey_ || bounds_.box.empty();
    if (newBounds) {
        bounds_ = brickEmbeddingBounds(v, e);
        boundsKey_ = bk;
        ++boundsBuilds_;
    }
    // The visibility hash decides: a colour edit that keeps the visible set reuses the grid.
    std::uint64_t hash = visHash_;
    if (tf.revision() != visRevision_ || newBounds) {
        const TfVisibility vis = tfVisibility(tf.image());
        visRevision_ = tf.revision();
        hash = vis.hash;
        if (!needsBuild({v.revision(), e.revision(), hash, 2})) return;
        visHash_ = hash;
        grid_ = occupancyFromEmbedding(bounds_, vis);
        upload();
    }
}

} // namespace mvr
