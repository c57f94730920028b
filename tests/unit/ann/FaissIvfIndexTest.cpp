#include "AnnTestData.h"
#include "ann/FaissIvfIndex.h"
#include "ann/NeighborIndexFactory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mvr::ann {
namespace {

using namespace test;

// docs/decisions.md D22/D23: with few lists probed faiss returns fewer than k results and pads with label −1;
// the reference used those as voxel indices. Here they must be (−1, +inf), after every real result.
TEST(FaissIvfIndex, FewerResultsThanKArePaddedWithMinusOne) {
    const auto x = clusteredPoints(5000, 8, 16, 81);
    const auto q = interpolatedQueries(x, 8, 200, 82);
    FaissIvfIndex index(64, 1, 1);
    index.build(x.data(), 5000, 8, {});
    const int k = 400; // lists hold ≈ 78 points on average
    const Knn r = search(index, q, k);
    std::size_t missing = 0;
    for (std::size_t i = 0; i < 200; ++i) {
        bool seenMissing = false;
        for (int j = 0; j < k; ++j) {
            const std::int64_t l = r.labels[i * k + j];
            if (l < 0) {
                EXPECT_EQ(l, -1);
                EXPECT_TRUE(std::isinf(r.dist[i * k + j]));
                seenMissing = true;
                ++missing;
            } else {
                EXPECT_FALSE(seenMissing) << "a real result after a missing one";
                EXPECT_LT(l, 5000);
            }
        }
    }
    EXPECT_GT(missing, 0u);
    index.setNprobe(64);
    const Knn all = search(index, q, k);
    for (auto l : all.labels) EXPECT_GE(l, 0);
}

TEST(FaissIvfIndex, DefaultsProbeMoreThanOneList) {
    FullDataParams p;
    p.backend = AnnBackend::FaissIvf;
    EXPECT_EQ(makeNeighborIndex(p)->searchParams().nprobe, FullDataParams{}.nprobe);
    EXPECT_GT(FullDataParams{}.nprobe, 1);
}

TEST(FaissIvfIndex, TrainingSampleIsDeterministic) {
    // 5000 points, 16 lists → trained on a 1024-point sample; single-threaded builds agree.
    const auto x = clusteredPoints(5000, 8, 16, 83);
    const auto q = interpolatedQueries(x, 8, 300, 84);
    FaissIvfIndex a(16, 2, 1), b(16, 2, 1);
    a.build(x.data(), 5000, 8, {});
    b.build(x.data(), 5000, 8, {});
    const Knn ra = search(a, q, 5), rb = search(b, q, 5);
    EXPECT_EQ(ra.labels, rb.labels);
    EXPECT_EQ(ra.dist, rb.dist);
}

TEST(FaissIvfIndex, NprobeIsClampedToTheListCount) {
    const auto x = clusteredPoints(1000, 4, 4, 85);
    FaissIvfIndex index(8, 1000, 1);
    index.build(x.data(), 1000, 4, {});
    EXPECT_EQ(index.effectiveNlist(), 8);
    const auto q = interpolatedQueries(x, 4, 20, 86);
    EXPECT_NO_THROW(search(index, q, 3));
}

} // namespace
} // namespace mvr::ann
