// The per-voxel tables filled slab by slab (what the renderer uploads) against the tables' own
// definitions written out here, over slabs that do not divide the volume, and the colour occupancy
// without a colour volume against the one from the colour volume.
#include "core/Phantom.h"
#include "core/derived/BrickOccupancy.h"
#include "core/derived/VoxelTables.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace mvr;

namespace {

Phantom smallPhantom() {
    PhantomParams p;
    p.size = 21; // 9261 voxels: slabs of 1000 leave a short last one
    p.dims = 3;
    return makePhantom(p);
}

// fill(first, count, out) over slabs of `slab` voxels, gathered into one table.
template <typename Fill>
std::vector<float> bySlabs(std::int64_t voxels, int perVoxel, std::int64_t slab, Fill&& fill) {
    std::vector<float> out(std::size_t(voxels * perVoxel), -7.f);
    for (std::int64_t first = 0; first < voxels; first += slab)
        fill(first, std::min(slab, voxels - first), out.data() + first * perVoxel);
    return out;
}

} // namespace

TEST(VoxelTableSlabs, EachSlabHoldsTheTablesDefinition) {
    const Phantom ph = smallPhantom();
    const Volume& v = ph.volume;
    const Embedding& e = ph.embedding;
    const ColorTfImage tf = rasterizeColorTf(ph.tf);
    const std::int64_t n = v.voxelCount();
    ASSERT_GT(v.maskedCount(), 0);
    ASSERT_LT(v.maskedCount(), n);

    const auto colors = bySlabs(n, 4, 1000, [&](std::int64_t f, std::int64_t c, float* o) {
        premultipliedColorVoxels(v, e, tf, f, c, o);
    });
    const auto emb = bySlabs(n, 4, 1000, [&](std::int64_t f, std::int64_t c, float* o) { embeddingVoxels(v, e, f, c, o); });
    const auto chan = bySlabs(n, 2, 1000, [&](std::int64_t f, std::int64_t c, float* o) { channelVoxels(v, 2, f, c, o); });
    std::int64_t visible = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        const std::size_t i4 = std::size_t(4 * i), i2 = std::size_t(2 * i);
        if (v.masked(i)) {
            for (int k = 0; k < 4; ++k) ASSERT_EQ(colors[i4 + k], 0.f) << i;
            for (int k = 0; k < 4; ++k) ASSERT_EQ(emb[i4 + k], 0.f) << i;
            ASSERT_EQ(chan[i2], 0.f);
            ASSERT_EQ(chan[i2 + 1], 0.f);
            continue;
        }
        const glm::dvec2 q = e.normalized(i);
        const Rgba c = tf.at(texelIndex(q.x, tf.size), texelIndex(q.y, tf.size));
        ASSERT_EQ(colors[i4 + 0], c.r * c.a) << i;
        ASSERT_EQ(colors[i4 + 1], c.g * c.a) << i;
        ASSERT_EQ(colors[i4 + 2], c.b * c.a) << i;
        ASSERT_EQ(colors[i4 + 3], c.a) << i;
        visible += c.a > 0.f;
        ASSERT_EQ(emb[i4 + 0], float(q.x)) << i;
        ASSERT_EQ(emb[i4 + 1], float(q.y)) << i;
        ASSERT_EQ(emb[i4 + 2], 1.f) << i;
        ASSERT_EQ(emb[i4 + 3], 0.f) << i;
        ASSERT_EQ(chan[i2], float(double(v.voxel(i)[2]) * channelScale(v, 2))) << i;
        ASSERT_EQ(chan[i2 + 1], 1.f) << i;
    }
    ASSERT_GT(visible, 0) << "the phantom's TF shows nothing: the colour check would be vacuous";

    // The whole-volume tables are the same values.
    EXPECT_EQ(premultipliedColorVolume(v, e, tf), colors);
    EXPECT_EQ(embeddingVolume(v, e), emb);
    EXPECT_EQ(channelVolume(v, 2), chan);
    // A range outside the volume is refused, not written past.
    std::vector<float> one(8);
    EXPECT_THROW(embeddingVoxels(v, e, n - 1, 2, one.data()), std::out_of_range);
    EXPECT_THROW(channelVoxels(v, 0, -1, 1, one.data()), std::out_of_range);
}

TEST(VoxelTableSlabs, TheColourOccupancyNeedsNoColourVolume) {
    const Phantom ph = smallPhantom();
    const ColorTfImage tf = rasterizeColorTf(ph.tf);
    for (int b : {2, 3}) {
        const BrickGrid fromVolume =
            occupancyFromColorVolume(ph.volume.size(), premultipliedColorVolume(ph.volume, ph.embedding, tf), b);
        const BrickGrid fromTf = occupancyFromColorTf(ph.volume, ph.embedding, tf, b);
        EXPECT_EQ(fromTf.bricks, fromVolume.bricks);
        EXPECT_EQ(fromTf.occupied, fromVolume.occupied) << "brick size " << b;
        EXPECT_GT(fromTf.occupiedCount(), 0);
        EXPECT_LT(fromTf.occupiedCount(), fromTf.count()) << "every brick occupied: the comparison would be vacuous";
    }
}
