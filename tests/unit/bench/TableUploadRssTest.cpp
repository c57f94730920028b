// The memory a per-voxel GPU table costs while it is built: on a software GL (llvmpipe, the
// machine's only GL) a texture lives in this process, so the table's own bytes are the least a
// build adds to the resident set. The tables are filled and uploaded slab by slab
// (render/VolumeTables.cpp), so the rise of the high-water mark during a build is the texture plus
// one slab (≤ 8 MiB) and some GL bookkeeping. Built whole on the CPU first (as before), the rise was
// the texture plus a second copy of it: ≥ 2× the table's bytes, which these bounds catch.
#include "bench/PeakRss.h"
#include "core/Phantom.h"
#include "render/DerivedTables.h"
#include "render/HeadlessContext.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

using namespace mvr;

namespace {

// The rise of the peak RSS over the RSS before `build`, in bytes.
std::int64_t peakRise(const std::function<void()>& build) {
    const std::int64_t before = bench::currentRssBytes();
    EXPECT_TRUE(bench::resetPeakRss()) << "/proc/self/clear_refs cannot be written on this machine";
    build();
    return bench::peakRssBytes() - before;
}

} // namespace

// 160³ voxels: a 4-float table is 65.5 MB, a 2-float one 32.8 MB, both well above the few MB of
// GL bookkeeping and the slab. k = 1.3: measured on llvmpipe the rises were 1.00–1.13× the table
// (the texture, and the 8 MiB slab on top of it for the 4-float tables); with the whole table built
// first (the slab as large as the volume) they were 2.00–2.13×.
TEST(TableUploadRss, APerVoxelTableCostsItsTextureNotASecondCopy) {
    auto ctx = HeadlessContext::create(isGlBackendAvailable(GlBackend::OsMesa) ? GlBackend::OsMesa : GlBackend::Egl);
    ctx->makeCurrent();
    PhantomParams p;
    p.size = 160;
    p.dims = 1;
    const Phantom ph = makePhantom(p);
    const std::int64_t voxels = ph.volume.voxelCount();
    constexpr double k = 1.3;
    {
        DerivedTables t;
        const std::int64_t table = voxels * 4 * std::int64_t(sizeof(float));
        const std::int64_t rise = peakRise([&] { t.embeddingVolume.update(ph.volume, ph.embedding); });
        ASSERT_TRUE(t.embeddingVolume.valid());
        EXPECT_GE(rise, table * 9 / 10) << "the texture is not in the process: is this a hardware GL?";
        std::printf("embedding volume: rise %.2f × its %lld bytes\n", double(rise) / double(table), (long long)table);
        EXPECT_LE(rise, std::int64_t(k * double(table))) << "embedding volume: a second copy of the table?";
        t.release();
    }
    {
        DerivedTables t;
        const std::int64_t table = voxels * 4 * std::int64_t(sizeof(float));
        t.colorTf.update(ph.tf); // 512² texels, not per voxel: outside the measured span
        const std::int64_t rise = peakRise([&] {
            t.colorVolume.update(ph.volume, ph.embedding, t.colorTf);
            t.occupancyColor.updateFromColorVolume(ph.volume, ph.embedding, t.colorTf, 1);
        });
        ASSERT_TRUE(t.colorVolume.valid() && t.occupancyColor.valid());
        EXPECT_GE(rise, table * 9 / 10);
        std::printf("colour volume: rise %.2f × its %lld bytes\n", double(rise) / double(table), (long long)table);
        EXPECT_LE(rise, std::int64_t(k * double(table))) << "colour volume: a second copy of the table?";
        t.release();
    }
    {
        DerivedTables t;
        const std::int64_t table = voxels * 2 * std::int64_t(sizeof(float));
        const std::int64_t rise = peakRise([&] { t.channelVolume.update(ph.volume, 0); });
        ASSERT_TRUE(t.channelVolume.valid());
        EXPECT_GE(rise, table * 9 / 10);
        std::printf("channel volume: rise %.2f × its %lld bytes\n", double(rise) / double(table), (long long)table);
        EXPECT_LE(rise, std::int64_t(k * double(table))) << "channel volume: a second copy of the table?";
        t.release();
    }
}
