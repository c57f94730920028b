// ann::MixtureSearch against the brute-force definition (naiveKnn, the oracle's distance formula):
// queries are weighted sums of up to 8 anchors, like trilinear samples of one cell.
#include "ann/MixtureSearch.h"

#include "AnnTestData.h"

#include <gtest/gtest.h>

#include <array>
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

// The trilinear weights of the 8 corners at (u, v, t) of a cell whose corners are 8 distinct anchors.
std::array<double, 8> trilinear(double u, double v, double t) {
    std::array<double, 8> w{};
    for (int c = 0; c < 8; ++c)
        w[std::size_t(c)] = ((c & 1) ? u : 1 - u) * ((c & 2) ? v : 1 - v) * ((c & 4) ? t : 1 - t);
    return w;
}

// The 8 corners' weights of the box [o, o + h]³ of the cell, as restrict() takes them.
std::vector<float> boxVertices(const double o[3], double h) {
    std::vector<float> vw;
    for (int v = 0; v < 8; ++v) {
        const auto w = trilinear(o[0] + ((v & 1) ? h : 0), o[1] + ((v & 2) ? h : 0), o[2] + ((v & 4) ? h : 0));
        for (const double x : w) vw.push_back(float(x));
    }
    return vw;
}

TEST(MixtureSearch, ABoxsRestrictedPointsGiveEveryQueryInTheBoxTheSameNeighbours) {
    // Neighbouring voxels of one cluster as the corners (as in a cell of a volume) and queries at
    // random positions in sub-boxes of the cell: scanning only the points restrict() keeps gives
    // the same labels and distances as scanning all, bit for bit, and keeps far fewer points.
    for (const int d : {12, 40}) {
        const std::int64_t n = 1500;
        const auto x = test::clusteredPoints(n, d, 5, 21 + std::uint64_t(d), 0.4);
        std::vector<std::int64_t> labels(static_cast<std::size_t>(n));
        std::iota(labels.begin(), labels.end(), 0);
        const MixtureSearch mix(x, d, labels);
        Random rng(5 + std::uint64_t(d));
        const int k = 2;
        std::int64_t kept = 0, boxesChecked = 0;
        for (int cell = 0; cell < 6; ++cell) {
            std::vector<float> anchors;
            for (int c = 0; c < 8; ++c) {
                const auto p = std::size_t(rng.next() % std::uint64_t(n));
                anchors.insert(anchors.end(), x.begin() + std::ptrdiff_t(p * d), x.begin() + std::ptrdiff_t((p + 1) * d));
            }
            MixtureSearch::Scratch s;
            mix.setAnchors(anchors.data(), 8, s);
            // The whole cell, then one of its halves restricted from it, then a quarter from that.
            MixtureSearch::Subset whole, half, quarter;
            const double o0[3] = {0, 0, 0}, o1[3] = {0.5, 0, 0.5}, o2[3] = {0.75, 0.25, 0.5};
            mix.restrict(boxVertices(o0, 1.0).data(), 8, k, s, nullptr, whole);
            mix.restrict(boxVertices(o1, 0.5).data(), 8, k, s, &whole, half);
            mix.restrict(boxVertices(o2, 0.25).data(), 8, k, s, &half, quarter);
            EXPECT_LE(half.ids.size(), whole.ids.size());
            EXPECT_LE(quarter.ids.size(), half.ids.size());
            kept += std::int64_t(quarter.ids.size());
            const std::pair<const double*, std::pair<double, const MixtureSearch::Subset*>> boxes[] = {
                {o0, {1.0, &whole}}, {o1, {0.5, &half}}, {o2, {0.25, &quarter}}};
            for (const auto& [o, hs] : boxes) {
                const auto [h, sub] = hs;
                for (int i = 0; i < 60; ++i) {
                    // Corners of the box included (i < 8): the hull's extreme points.
                    const double u = o[0] + h * (i < 8 ? double(i & 1) : rng.uniform());
                    const double v = o[1] + h * (i < 8 ? double((i >> 1) & 1) : rng.uniform());
                    const double t = o[2] + h * (i < 8 ? double((i >> 2) & 1) : rng.uniform());
                    const auto wd = trilinear(u, v, t);
                    float w[8];
                    std::vector<float> q(static_cast<std::size_t>(d));
                    for (int c = 0; c < 8; ++c) w[c] = float(wd[std::size_t(c)]);
                    for (int j = 0; j < d; ++j) {
                        double a = 0;
                        for (int c = 0; c < 8; ++c) a += wd[std::size_t(c)] * anchors[std::size_t(c) * d + j];
                        q[std::size_t(j)] = float(a);
                    }
                    std::int64_t la[k], lb[k];
                    float da[k], db[k];
                    mix.search(w, q.data(), k, la, da, s);
                    mix.search(w, q.data(), k, lb, db, s, sub);
                    for (int j = 0; j < k; ++j) {
                        EXPECT_EQ(la[j], lb[j]) << "d " << d << " cell " << cell << " box h " << h << " query " << i;
                        EXPECT_EQ(da[j], db[j]);
                    }
                    ++boxesChecked;
                }
            }
        }
        EXPECT_EQ(boxesChecked, 6 * 3 * 60);
        // The bound prunes: a quarter box keeps 186 (d 12) and 298 (d 40) of the 1500 points; with
        // the expanded distance's own vertex values instead of Σ_c w_c ‖a_c − p‖² it kept 431 and 449.
        EXPECT_LT(kept / 6, 350) << "d " << d << ": points kept per quarter box, of " << n;
    }
}

TEST(MixtureSearch, RestrictRejectsBadArguments) {
    const int d = 10;
    const auto x = test::clusteredPoints(50, d, 2, 3);
    std::vector<std::int64_t> labels(50);
    std::iota(labels.begin(), labels.end(), 0);
    const MixtureSearch mix(x, d, labels);
    MixtureSearch::Scratch s, other;
    mix.setAnchors(x.data(), 2, s);
    mix.setAnchors(x.data(), 3, other);
    const float vw[4] = {1.f, 0.f, 0.f, 1.f};
    MixtureSearch::Subset a, b;
    EXPECT_THROW(mix.restrict(vw, 0, 2, s, nullptr, a), std::invalid_argument);
    EXPECT_THROW(mix.restrict(vw, 9, 2, s, nullptr, a), std::invalid_argument);
    EXPECT_THROW(mix.restrict(vw, 2, 0, s, nullptr, a), std::invalid_argument);
    mix.restrict(vw, 2, 2, s, nullptr, a);
    EXPECT_THROW(mix.restrict(vw, 2, 2, s, &a, a), std::invalid_argument); // in place
    float vw3[6] = {1.f, 0.f, 0.f, 0.f, 1.f, 0.f};
    EXPECT_THROW(mix.restrict(vw3, 2, 2, other, &a, b), std::invalid_argument); // other anchors
    std::int64_t l[2];
    float dist[2];
    EXPECT_THROW(mix.search(vw3, x.data(), 2, l, dist, other, &a), std::invalid_argument);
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
