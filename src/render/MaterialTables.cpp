#include "render/MaterialTables.h"

#include "core/MarchingCubesTables.h"
#include "core/derived/MaterialCleanup.h"
#include "core/derived/VoxelTables.h"
#include "core/Error.h"

#include <chrono>
#include <string>

namespace mvr {

namespace {
void uploadIdVolume(gl::Texture& t, VolumeSize s, const std::vector<std::uint8_t>& data) {
    if (!t || t.width() != s.x || t.height() != s.y || t.depth() != s.z) {
        t = gl::Texture::create3D(GL_R8UI, s.x, s.y, s.z);
        t.setFilter(GL_NEAREST, GL_NEAREST);
        t.setWrap(GL_CLAMP_TO_EDGE);
    }
    t.upload(GL_RED_INTEGER, GL_UNSIGNED_BYTE, data.data());
}
} // namespace

void MaterialIdImageTable::update(const TransferFunction& tf) {
    if (!needsBuild({tf.materialRevision(), 0, 0, 0})) return;
    image_ = rasterizeMaterialIds(tf);
    revision_ = nextRevision();
    if (!texture_ || texture_.width() != image_.size) {
        texture_ = gl::Texture::create2D(GL_R8UI, image_.size, image_.size);
        texture_.setFilter(GL_NEAREST, GL_NEAREST);
        texture_.setWrap(GL_CLAMP_TO_EDGE);
    }
    texture_.upload(GL_RED_INTEGER, GL_UNSIGNED_BYTE, image_.texels.data());
}

void MaterialVolumeTable::update(const Volume& v, const Embedding& e, const MaterialIdImageTable& ids) {
    if (!needsBuild({v.revision(), e.revision(), ids.revision(), 0})) return;
    data_ = materialVolume(v, e, ids.image());
    revision_ = nextRevision();
    uploadIdVolume(texture_, v.size(), data_);
}

void CleanMaterialVolumeTable::update(const Volume& v, const MaterialVolumeTable& raw) {
    if (!needsBuild({v.revision(), raw.revision(), 1, 0})) return;
    uploadIdVolume(texture_, v.size(), removeIsolatedVoxels(raw.data(), v.size()));
}

void TransitionTable::update(const TransferFunction& tf) {
    if (!needsBuild({tf.transitionRevision(), 0, 0, 0})) return;
    image_ = rasterizeTransitions(tf);
    revision_ = nextRevision();
    const TransitionImage& img = image_;
    if (!texture_) {
        texture_ = gl::Texture::create2D(GL_RGBA32F, TransitionImage::kSize, TransitionImage::kSize);
        texture_.setFilter(GL_NEAREST, GL_NEAREST);
        texture_.setWrap(GL_CLAMP_TO_EDGE);
    }
    texture_.upload(GL_RGBA, GL_FLOAT, img.texels.data());
}

void SurfaceNetTable::update(const Volume& v, const MaterialVolumeTable& raw, bool clutterRemoval, int smoothing) {
    if (!needsBuild({v.revision(), raw.revision(), clutterRemoval ? 1u : 0u, std::uint64_t(smoothing)})) return;
    normals_ = gl::Texture();
    surfaceCubes_ = gpuBytes_ = 0;
    const VolumeSize s = v.size();
    GLint max3D = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
    if (s.x + 1 > max3D || s.y + 1 > max3D || s.z + 1 > max3D)
        throw InputError(v.source(), "size",
                         "material-surfacenets: a volume of at most " + std::to_string(max3D - 1) +
                             " voxels per axis (its surface texture has one texel more, GL_MAX_3D_TEXTURE_SIZE = " +
                             std::to_string(max3D) + ")",
                         std::to_string(s.x) + "×" + std::to_string(s.y) + "×" + std::to_string(s.z));
    const auto t0 = std::chrono::steady_clock::now();
    const SurfaceNet net = clutterRemoval ? extractSurfaceNet(removeIsolatedVoxels(raw.data(), s), s, smoothing)
                                          : extractSurfaceNet(raw.data(), s, smoothing);
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const glm::ivec3 c = net.cells;
    gl::Texture vertices = gl::Texture::create3D(GL_RGBA32F, c.x, c.y, c.z);
    vertices.setFilter(GL_NEAREST, GL_NEAREST);
    vertices.setWrap(GL_CLAMP_TO_EDGE);
    vertices.upload(GL_RGBA, GL_FLOAT, net.vertices.data());
    gl::Texture normals = gl::Texture::create3D(GL_RGBA16F, c.x, c.y, c.z);
    normals.setFilter(GL_NEAREST, GL_NEAREST);
    normals.setWrap(GL_CLAMP_TO_EDGE);
    normals.upload(GL_RGBA, GL_FLOAT, net.normals.data()); // half-precision values: converted exactly
    texture_ = std::move(vertices);
    normals_ = std::move(normals);
    surfaceCubes_ = net.surfaceCubes;
    gpuBytes_ = net.gpuBytes();
}

void SurfaceNetTable::release() {
    GpuTable::release();
    normals_ = gl::Texture();
}

void McTriangleTable::update() {
    if (!needsBuild({1, 0, 0, 0})) return;
    std::vector<std::int8_t> data(256 * 16);
    for (std::size_t c = 0; c < 256; ++c)
        for (std::size_t k = 0; k < 16; ++k) data[c * 16 + k] = mc::kTriTable[c][k];
    texture_ = gl::Texture::create2D(GL_R8I, 16, 256);
    texture_.setFilter(GL_NEAREST, GL_NEAREST);
    texture_.setWrap(GL_CLAMP_TO_EDGE);
    texture_.upload(GL_RED_INTEGER, GL_BYTE, data.data());
}

} // namespace mvr
