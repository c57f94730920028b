// ann::MixtureSearch against the brute-force definition (naiveKnn, the oracle's distance formula):
// queries are weighted sums of up to 8 anchors, like trilinear samples of one cell.
#include "ann/MixtureSearch.h"

#include "AnnTestData.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace mvr::ann {
namespace {

struct Mixtures {
    std::vector<float> anchors;  // m × d
    std::vector<float> weights;  // nq × m, each row sums to 1
    std::vector<float> queries;  // nq × d, computed like the sample collector (double, then float)
};

// Anchors: m data points, from different clusters or one; queries: random convex weights.
Mixtures mixtures(const std::vector<float>& x, int d, int m, std::int64_t nq, std::uint64_t seed) {
    Random rng(seed);
    const std::int64_t n = std::int64_t(x.size()) / d;
    Mixtures r;
    for (int c = 0; c < m; ++c) {
        const auto p = std::size_t(rng.next() % std::uint64_t(n));
        r.anchors.insert(r.anchors.end(), x.begin() + std::ptrdiff_t(p * d), x.begin() + std::ptrdiff_t((p + 1) * d));
    }
    for (std::int64_t q = 0; q < nq; ++q) {
        std::vector<double> w(static_cast<std::size_t>(m));
        double sum = 0;
        for (double& v : w) sum += (v = rng.uniform() * rng.uniform()); // often one corner dominates
        for (double& v : w) v /= sum;
        for (int c = 0; c < m; ++c) r.weights.push_back(float(w[std::size_t(c)]));
        for (int j = 0; j < d; ++j) {
            double a = 0;
            for (int c = 0; c < m; ++c) a += w[std::size_t(c)] * r.anchors[std::size_t(c) * d + j];
            r.queries.push_back(float(a));
        }
    }
    return r;
}

TEST(MixtureSearch, SameNeighboursAsBruteForceExceptNearTies) {
    for (const int d : {12, 40, 101}) {
        const std::int64_t n = 1500;
        const auto x = test::clusteredPoints(n, d, 6, 7 + std::uint64_t(d), 0.3);
        std::vector<std::int64_t> labels(static_cast<std::size_t>(n));
        for (std::int64_t i = 0; i < n; ++i) labels[std::size_t(i)] = 10 * i + 3; // not positions
        const MixtureSearch mix(x, d, labels);
        for (const int m : {1, 3, 8}) {
            const int k = 4;
            const Mixtures q = mixtures(x, d, m, 300, 11 + std::uint64_t(m));
            const test::Knn truth = test::naiveKnn(x, labels, d, q.queries, k);
            MixtureSearch::Scratch s;
            mix.setAnchors(q.anchors.data(), m, s);
            std::int64_t differ = 0;
            for (std::int64_t i = 0; i < 300; ++i) {
                std::int64_t l[k];
                float dist[k];
                mix.search(q.weights.data() + i * m, q.queries.data() + i * d, k, l, dist, s);
                for (int j = 0; j < k; ++j) {
                    const std::size_t t = std::size_t(i) * k + std::size_t(j);
                    if (l[j] == truth.labels[t]) {
                        EXPECT_EQ(dist[j], truth.dist[t]); // the oracle's formula, bit for bit
                    } else {
                        ++differ; // only a near tie may come out the other way
                        EXPECT_NEAR(dist[j], truth.dist[t], 1e-5 * (1 + truth.dist[t])) << "d " << d << " m " << m;
                    }
                }
            }
            EXPECT_LE(differ, 2) << "d " << d << " m " << m;
        }
    }
}

TEST(MixtureSearch, DuplicateAnchorsAndAPointThatIsTheQuery) {
    const int d = 16;
    const std::int64_t n = 200;
    const auto x = test::clusteredPoints(n, d, 3, 5);
    std::vector<std::int64_t> labels(static_cast<std::size_t>(n));
    std::iota(labels.begin(), labels.end(), 0);
    const MixtureSearch mix(x, d, labels);
    // Anchor 0 twice (a clamped face repeats a corner): weight on both, the query is point 17.
    std::vector<float> anchors(x.begin() + 17 * d, x.begin() + 18 * d);
    anchors.insert(anchors.end(), anchors.begin(), anchors.end());
    MixtureSearch::Scratch s;
    mix.setAnchors(anchors.data(), 2, s);
    const float w[2] = {0.25f, 0.75f};
    std::int64_t l[3];
    float dist[3];
    mix.search(w, x.data() + 17 * d, 3, l, dist, s);
    EXPECT_EQ(l[0], 17);
    EXPECT_EQ(dist[0], 0.f);
    EXPECT_LT(dist[0], dist[1]);
    EXPECT_LE(dist[1], dist[2]);
}

TEST(MixtureSearch, MoreNeighboursThanPointsArePaddedAndBadArgumentsThrow) {
    const int d = 10;
    const auto x = test::clusteredPoints(3, d, 1, 9);
    const MixtureSearch mix(x, d, {5, 6, 7});
    MixtureSearch::Scratch s;
    mix.setAnchors(x.data(), 1, s);
    const float w[1] = {1.f};
    std::int64_t l[5];
    float dist[5];
    mix.search(w, x.data(), 5, l, dist, s);
    EXPECT_EQ(l[0], 5);
    for (int j = 3; j < 5; ++j) {
        EXPECT_EQ(l[j], -1);
        EXPECT_TRUE(std::isinf(dist[j]));
    }
    EXPECT_THROW(mix.setAnchors(x.data(), 0, s), std::invalid_argument);
    EXPECT_THROW(mix.setAnchors(x.data(), 9, s), std::invalid_argument);
    EXPECT_THROW(mix.search(w, x.data(), 0, l, dist, s), std::invalid_argument);
    EXPECT_THROW(MixtureSearch(x, d, {1, 2}), std::invalid_argument);
    EXPECT_THROW(MixtureSearch(std::vector<float>(x.begin(), x.end() - 1), d, {5, 6, 7}), std::invalid_argument);
}

TEST(MixtureSearch, PaysOnceACellHasMoreThanTwiceTheBreakEvenQueries) {
    // m·d products per cell against (d − m) saved per query and point: break-even m·d/(d − m).
    EXPECT_FALSE(MixtureSearch::pays(8, 40, 20)); // 20 · 32 = 640 = 2 · 8 · 40
    EXPECT_TRUE(MixtureSearch::pays(8, 40, 21));
    EXPECT_FALSE(MixtureSearch::pays(8, 8, 1 << 20)); // no fewer operations per query
    EXPECT_FALSE(MixtureSearch::pays(0, 40, 1 << 20));
    EXPECT_TRUE(MixtureSearch::pays(1, 4, 3));
}

} // namespace
} // namespace mvr::ann
