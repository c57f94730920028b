#include "render/VolumeTables.h"

#include "core/derived/VoxelTables.h"
#include "render/gl/GlError.h"

namespace mvr {

namespace {
gl::Texture makeVolumeTexture(GLenum format, VolumeSize s, GLenum filter) {
    gl::Texture t = gl::Texture::create3D(format, s.x, s.y, s.z);
    t.setFilter(filter, filter);
    t.setWrap(GL_CLAMP_TO_EDGE);
    return t;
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
    data_ = premultipliedColorVolume(v, e, tf.image());
    if (!texture_ || texture_.width() != v.width() || texture_.height() != v.height() || texture_.depth() != v.depth())
        texture_ = makeVolumeTexture(GL_RGBA32F, v.size(), GL_LINEAR);
    texture_.upload(GL_RGBA, GL_FLOAT, data_.data());
    return true;
}

void EmbeddingVolumeTable::update(const Volume& v, const Embedding& e) {
    if (!needsBuild({v.revision(), e.revision(), 0, 0})) return;
    const std::vector<float> data = embeddingVolume(v, e);
    texture_ = makeVolumeTexture(GL_RGBA32F, v.size(), GL_LINEAR);
    texture_.upload(GL_RGBA, GL_FLOAT, data.data());
}

void ChannelVolumeTable::update(const Volume& v, int channel) {
    if (!needsBuild({v.revision(), std::uint64_t(channel), 0, 0})) return;
    const std::vector<float> data = channelVolume(v, channel);
    texture_ = makeVolumeTexture(GL_RG32F, v.size(), GL_LINEAR);
    texture_.upload(GL_RG, GL_FLOAT, data.data());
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

void OccupancyTable::updateFromColorVolume(const Volume& v, const ColorVolumeTable& colors, Revision colorsBuild) {
    if (!needsBuild({v.revision(), colorsBuild, 1, 0})) return;
    grid_ = occupancyFromColorVolume(v.size(), colors.data());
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
