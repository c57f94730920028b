#include "AnnTestData.h"
#include "ann/ExactIndex.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mvr::ann {
namespace {

using namespace test;

class ExactIndexVsNaive : public ::testing::TestWithParam<int> {};

TEST_P(ExactIndexVsNaive, IdenticalLabelsAndDistances) {
    const int d = GetParam();
    const auto x = clusteredPoints(5000, d, 12, 11 + d);
    const auto q = interpolatedQueries(x, d, 300, 12 + d);
    std::vector<std::int64_t> labels(5000);
    std::iota(labels.begin(), labels.end(), 0);
    ExactIndex index;
    index.build(x.data(), 5000, d, {});
    const int k = 10;
    const Knn truth = naiveKnn(x, labels, d, q, k);
    for (int threads : {1, 2}) {
        const Knn got = search(index, q, k, threads);
        EXPECT_EQ(got.labels, truth.labels) << "threads " << threads;
        EXPECT_EQ(got.dist, truth.dist) << "threads " << threads;
    }
}

INSTANTIATE_TEST_SUITE_P(Exact, ExactIndexVsNaive, ::testing::Values(3, 16));

TEST(ExactIndex, TiesGoToTheSmallerLabelNotTheSmallerPosition) {
    // Four copies of one point with labels in descending order of position.
    const std::vector<float> x = {1, 1, 1, 1, 1, 1, 1, 1, 5, 5};
    const std::vector<std::int64_t> labels = {40, 30, 20, 10, 99};
    ExactIndex index;
    index.build(x.data(), 5, 2, labels);
    const std::vector<float> q = {1, 1};
    const Knn r = search(index, q, 3);
    EXPECT_EQ(r.labels, (std::vector<std::int64_t>{10, 20, 30}));
    EXPECT_EQ(r.dist, (std::vector<float>{0, 0, 0}));
}

TEST(ExactIndex, MoreNeighboursThanPointsGivesMinusOneAndInfinity) {
    const std::vector<float> x = {0, 0, 1, 0, 0, 3};
    ExactIndex index;
    index.build(x.data(), 3, 2, {7, 8, 9});
    const std::vector<float> q = {0, 0, 0, 2.5f};
    const Knn r = search(index, q, 5);
    EXPECT_EQ(r.labels, (std::vector<std::int64_t>{7, 8, 9, -1, -1, 9, 7, 8, -1, -1}));
    for (int j : {3, 4, 8, 9}) EXPECT_TRUE(std::isinf(r.dist[std::size_t(j)]));
}

TEST(ExactIndex, EmptyIndexAnswersOnlyMissing) {
    ExactIndex index;
    index.build(nullptr, 0, 4, {});
    const std::vector<float> q(8, 0.f);
    const Knn r = search(index, q, 2);
    EXPECT_EQ(r.labels, (std::vector<std::int64_t>(4, -1)));
}

TEST(ExactIndex, RejectsBadArguments) {
    ExactIndex index;
    std::vector<float> q(4);
    std::vector<std::int64_t> l(4);
    std::vector<float> dd(4);
    EXPECT_THROW(index.search(q.data(), 1, 1, l.data(), dd.data()), std::logic_error); // not built
    const std::vector<float> x = {0, 0, 1, 1};
    EXPECT_THROW(index.build(x.data(), 2, 2, {1}), std::invalid_argument); // label count
    EXPECT_THROW(index.build(x.data(), 2, 0, {}), std::invalid_argument);
    index.build(x.data(), 2, 2, {});
    EXPECT_THROW(index.search(q.data(), 1, 0, l.data(), dd.data()), std::invalid_argument);
}

} // namespace
} // namespace mvr::ann
