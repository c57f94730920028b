#include "AnnTestData.h"
#include "ann/ContentHash.h"
#include "ann/HnswIndex.h"
#include "ann/VoxelIndexSource.h"
#include "core/Volume.h"

#include <gtest/gtest.h>

#include <set>

namespace mvr::ann {
namespace {

using namespace test;

// 20×20×10 voxels, D = 3: the lower half (z < 5) is all-zero background, the rest random,
// plus a block of voxels that repeat one non-zero value.
Volume backgroundVolume() {
    const VolumeSize size{20, 20, 10};
    const int d = 3;
    std::vector<float> v(std::size_t(size.voxels()) * d, 0.f);
    Random rng(91);
    for (int z = 5; z < 10; ++z)
        for (int y = 0; y < 20; ++y)
            for (int x = 0; x < 20; ++x)
                for (int k = 0; k < d; ++k)
                    v[std::size_t((x + 20 * (y + 20 * z)) * d + k)] = float(rng.uniform(0.1, 1.0));
    for (int x = 0; x < 5; ++x) // five voxels at z = 9, y = 0 with one value
        for (int k = 0; k < d; ++k) v[std::size_t((x + 20 * (0 + 20 * 9)) * d + k)] = 0.5f;
    return Volume(size, d, std::move(v));
}

TEST(DedupVoxelIndexSource, AllZeroBackgroundCollapsesToOneEntry) {
    const Volume vol = backgroundVolume();
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    const std::int64_t background = 20 * 20 * 5;
    EXPECT_EQ(s.keptCount(), 4000);
    EXPECT_EQ(s.maskedCount(), 0);
    // background → 1, the five repeated voxels → 1, the other 1995 random voxels are unique.
    EXPECT_EQ(s.uniqueCount(), 1 + 1 + (2000 - 5));
    EXPECT_EQ(s.duplicatesRemoved(), (background - 1) + 4);
    // The representative is the smallest voxel index, and its group lists all members.
    EXPECT_EQ(s.representatives().front(), 0);
    const auto zeros = s.members(0);
    ASSERT_EQ(std::int64_t(zeros.size()), background);
    for (std::int64_t i = 0; i < background; ++i) EXPECT_EQ(zeros[std::size_t(i)], i);
    const std::int64_t rep = vol.index(0, 0, 9);
    EXPECT_EQ(s.members(rep).size(), 5u);
    EXPECT_TRUE(s.members(rep + 1).empty()); // a duplicate is not a representative
    EXPECT_EQ(s.groupOf(rep + 1), -1);
    EXPECT_TRUE(std::is_sorted(s.representatives().begin(), s.representatives().end()));
    const auto unique = s.gatherUnique(vol);
    EXPECT_EQ(unique.size(), std::size_t(s.uniqueCount()) * 3);
    EXPECT_EQ(unique[0], 0.f);
}

TEST(DedupVoxelIndexSource, MaskedVoxelsAreAbsent) {
    Volume vol = backgroundVolume();
    std::vector<std::uint8_t> mask(std::size_t(vol.voxelCount()), 0);
    for (std::int64_t v = 0; v < vol.voxelCount(); v += 3) mask[std::size_t(v)] = 1;
    vol.setMask(mask);
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    EXPECT_EQ(s.maskedCount(), vol.maskedCount());
    std::int64_t covered = 0;
    for (std::int64_t g = 0; g < s.uniqueCount(); ++g) {
        EXPECT_FALSE(vol.masked(s.representatives()[std::size_t(g)]));
        for (std::int64_t m : s.groupMembers(g)) {
            EXPECT_FALSE(vol.masked(m));
            ++covered;
        }
    }
    EXPECT_EQ(covered, s.keptCount());
    // The background group's representative is the first unmasked zero voxel (voxel 1).
    EXPECT_EQ(s.representatives().front(), 1);

    // Searching the masked voxels' own values never returns a masked voxel.
    HnswIndex index(8, 50, 32, 1);
    const auto data = s.gatherUnique(vol);
    index.build(data.data(), s.uniqueCount(), 3, s.representatives());
    std::vector<float> q;
    for (std::int64_t v = 0; v < vol.voxelCount(); v += 3) q.insert(q.end(), vol.voxel(v), vol.voxel(v) + 3);
    const Knn r = search(index, q, 4);
    for (auto l : r.labels) {
        ASSERT_GE(l, 0);
        EXPECT_FALSE(vol.masked(l));
        EXPECT_GE(s.groupOf(l), 0);
    }
}

TEST(DedupVoxelIndexSource, NegativeZeroEqualsZero) {
    std::vector<float> v = {0.f, 0.f, -0.f, 0.f, 0.f, -0.f, 1.f, 2.f};
    const Volume vol(VolumeSize{4, 1, 1}, 2, v);
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    EXPECT_EQ(s.uniqueCount(), 2);
    EXPECT_EQ(s.members(0).size(), 3u);
}

TEST(DedupVoxelIndexSource, ResultIsIndependentOfThreads) {
    const Volume vol = backgroundVolume();
    ContentHash a, b;
    VoxelIndexSource::fromVolume(vol, {}, 1).hashInto(a);
    VoxelIndexSource::fromVolume(vol, {}, 2).hashInto(b);
    EXPECT_EQ(a.digest(), b.digest());
}

TEST(DedupVoxelIndexSource, FullyMaskedVolumeGivesAnEmptySource) {
    Volume vol = backgroundVolume();
    vol.setMask(std::vector<std::uint8_t>(std::size_t(vol.voxelCount()), 1));
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    EXPECT_EQ(s.uniqueCount(), 0);
    EXPECT_EQ(s.keptCount(), 0);
}

} // namespace
} // namespace mvr::ann
