#include "render/FullDataAtlas.h"

#include "core/Error.h"

#include <algorithm>
#include <vector>

namespace mvr {

AtlasLayout AtlasLayout::plan(VolumeSize v, int dims, std::int64_t max3D) {
    AtlasLayout l;
    l.bricks = (dims + 1 + 3) / 4;
    const std::int64_t fx = max3D / std::max(v.x, 1), fy = max3D / std::max(v.y, 1), fz = max3D / std::max(v.z, 1);
    if (fx < 1 || fy < 1 || fz < 1)
        throw InputError("<volume>", "size", "extents ≤ GL_MAX_3D_TEXTURE_SIZE = " + std::to_string(max3D),
                         std::to_string(v.x) + "x" + std::to_string(v.y) + "x" + std::to_string(v.z));
    const std::int64_t bx = std::min<std::int64_t>(l.bricks, fx);
    const std::int64_t by = std::min<std::int64_t>((l.bricks + bx - 1) / bx, fy);
    const std::int64_t bz = (l.bricks + bx * by - 1) / (bx * by);
    if (bz > fz)
        throw InputError("<volume>", "dims",
                         "a D-dim atlas that fits GL_MAX_3D_TEXTURE_SIZE = " + std::to_string(max3D) + " per axis",
                         std::to_string(dims) + " dimensions need " + std::to_string(l.bricks) + " bricks");
    l.grid = glm::ivec3(int(bx), int(by), int(bz));
    l.size = glm::ivec3(int(bx) * v.x, int(by) * v.y, int(bz) * v.z);
    return l;
}

void FullDataAtlas::update(const Volume& v, const gl::GlLimits& limits) {
    if (!needsBuild({v.revision(), std::uint64_t(limits.max3DTextureSize), 0, 0})) return;
    layout_ = AtlasLayout::plan(v.size(), v.dims(), limits.max3DTextureSize);
    dims_ = v.dims();
    size_ = v.size();
    texture_ = gl::Texture::create3D(GL_RGBA32F, layout_.size.x, layout_.size.y, layout_.size.z);
    texture_.setFilter(GL_LINEAR, GL_LINEAR);
    texture_.setWrap(GL_CLAMP_TO_EDGE);
    // Each brick is filled and uploaded a slab of z slices at a time (at most ~8 MB, at least a
    // slice), so the CPU holds a slab, not a copy of the brick next to the texture.
    const std::int64_t plane = std::int64_t(v.width()) * v.height();
    const int slabSlices = int(std::clamp<std::int64_t>((std::int64_t(8) << 20) / std::max<std::int64_t>(plane * 16, 1), 1, v.depth()));
    std::vector<float> slab(std::size_t(plane) * std::size_t(slabSlices) * 4);
    for (int b = 0; b < layout_.bricks; ++b) {
        const glm::ivec3 g(b % layout_.grid.x, (b / layout_.grid.x) % layout_.grid.y,
                           b / (layout_.grid.x * layout_.grid.y));
        for (int z0 = 0; z0 < v.depth(); z0 += slabSlices) {
            const int nz = std::min(slabSlices, v.depth() - z0);
            const std::int64_t first = plane * z0, count = plane * nz;
            for (std::int64_t i = 0; i < count; ++i) {
                const float o = v.masked(first + i) ? 0.f : 1.f;
                const float* x = v.voxel(first + i);
                for (int c = 0; c < 4; ++c) {
                    const int j = b * 4 + c;
                    slab[std::size_t(4 * i + c)] = j < dims_ ? x[j] * o : (j == dims_ ? o : 0.f);
                }
            }
            texture_.uploadRegion(g.x * v.width(), g.y * v.height(), g.z * v.depth() + z0, v.width(), v.height(), nz,
                                  GL_RGBA, GL_FLOAT, slab.data());
            if (b + 1 == layout_.bricks) v.dropResidentValues(first, count); // a mapped volume's pages, once uploaded
        }
    }
}

} // namespace mvr
