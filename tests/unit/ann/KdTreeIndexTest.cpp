// The k-d tree is an exact search: every answer must equal the plain O(N·Q) definition bit for bit
// (labels, distances and the order of ties), whatever the dimension, k, thread count or data shape.
#include "AnnTestData.h"
#include "ann/KdTreeIndex.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mvr::ann {
namespace {

using namespace test;

std::vector<std::int64_t> shuffledLabels(std::int64_t n, std::uint64_t seed) {
    std::vector<std::int64_t> labels(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) labels[std::size_t(i)] = 3 * (n - i) + 7; // descending: ties by label ≠ by position
    Random rng(seed);
    for (std::int64_t i = n - 1; i > 0; --i) std::swap(labels[std::size_t(i)], labels[rng.next() % std::uint64_t(i + 1)]);
    return labels;
}

class KdTreeVsNaive : public ::testing::TestWithParam<int> {};

TEST_P(KdTreeVsNaive, IdenticalLabelsDistancesAndTieOrder) {
    const int d = GetParam();
    const std::int64_t n = 6000;
    auto x = clusteredPoints(n, d, 10, 100 + d, 0.05);
    // Exact duplicates (as voxel data has before merging) and points on a lattice (equal coordinates
    // in every split dimension) make ties in distance and in the splits.
    for (std::int64_t i = 0; i < 600; ++i) std::copy_n(&x[std::size_t(i) * d], d, &x[std::size_t(i + 600) * d]);
    for (std::int64_t i = 1200; i < 1800; ++i)
        for (int j = 0; j < d; ++j) x[std::size_t(i) * d + j] = float(int((i * (j + 3)) % 5) - 2) * 0.25f;
    const auto labels = shuffledLabels(n, 5 + d);
    auto q = interpolatedQueries(x, d, 400, 200 + d);
    // Queries exactly on indexed points and on lattice points, and one far outside the data.
    for (int i = 0; i < 40; ++i) std::copy_n(&x[std::size_t(i * 37) * d], d, &q[std::size_t(i) * d]);
    for (int j = 0; j < d; ++j) q[std::size_t(41) * d + j] = 50.f;
    KdTreeIndex index;
    index.build(x.data(), n, d, labels);
    EXPECT_GT(index.leafCount(), n / KdTreeIndex::kLeafSize);
    for (int k : {1, 2, 5, 16}) {
        const Knn truth = naiveKnn(x, labels, d, q, k);
        for (int threads : {1, 2}) {
            const Knn got = search(index, q, k, threads);
            EXPECT_EQ(got.labels, truth.labels) << "d " << d << " k " << k << " threads " << threads;
            EXPECT_EQ(got.dist, truth.dist) << "d " << d << " k " << k << " threads " << threads;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(KdTree, KdTreeVsNaive, ::testing::Values(1, 2, 3, 8, 16, 40));

TEST(KdTreeIndex, AllPointsIdenticalStillSplitsAndAnswersBySmallestLabel) {
    const std::int64_t n = 200; // far more than a leaf holds, no dimension to split on
    const std::vector<float> x(std::size_t(n) * 3, 0.5f);
    const auto labels = shuffledLabels(n, 1);
    KdTreeIndex index;
    index.build(x.data(), n, 3, labels);
    EXPECT_GT(index.leafCount(), 1);
    const std::vector<float> q = {0.5f, 0.5f, 0.5f, 1.f, 1.f, 1.f};
    const Knn truth = naiveKnn(x, labels, 3, q, 4);
    const Knn got = search(index, q, 4);
    EXPECT_EQ(got.labels, truth.labels);
    EXPECT_EQ(got.dist, truth.dist);
}

TEST(KdTreeIndex, BuildIsDeterministicAndSaveLoadRebuildsTheSameTree) {
    const int d = 8;
    const auto x = clusteredPoints(3000, d, 6, 77, 0.03);
    const auto q = interpolatedQueries(x, d, 200, 78);
    KdTreeIndex a, b;
    a.build(x.data(), 3000, d, {});
    b.build(x.data(), 3000, d, {});
    EXPECT_EQ(a.leafCount(), b.leafCount());
    EXPECT_EQ(a.depth(), b.depth());
    TempDir dir;
    a.save(dir.path() / "t.mvrann");
    KdTreeIndex c;
    c.load(dir.path() / "t.mvrann");
    EXPECT_EQ(c.leafCount(), a.leafCount());
    const Knn ra = search(a, q, 4), rc = search(c, q, 4);
    EXPECT_EQ(ra.labels, rc.labels);
    EXPECT_EQ(ra.dist, rc.dist);
}

} // namespace
} // namespace mvr::ann
