// ann::IndexSubsample and the subsampled index of IndexCache: the picks are real, distinct unique
// points; M = N is the full index; k-means medoids repeat for a seed; the nearest-neighbour error
// against exact search over every point grows as M shrinks; auto keeps the full index below its
// threshold; a subsampled index is keyed apart and loads back with the same points.
#include "AnnTestData.h"
#include "ann/IndexCache.h"
#include "ann/IndexSubsample.h"

#include <gtest/gtest.h>

#include <set>

namespace mvr::ann {
namespace {

using namespace test;

// 24×24×16 voxels, D = 8, clustered values and a zero background slab (one merged group).
Volume makeVolume(std::uint64_t seed) {
    const VolumeSize size{24, 24, 16};
    const int d = 8;
    auto x = clusteredPoints(size.voxels(), d, 12, seed);
    for (std::int64_t v = 0; v < 24 * 24 * 2; ++v)
        for (int k = 0; k < d; ++k) x[std::size_t(v) * d + k] = 0.f;
    return Volume(size, d, std::move(x));
}

FullDataParams params(IndexSubsample s, double fraction, const TempDir& dir) {
    FullDataParams p;
    p.backend = AnnBackend::Hnsw;
    p.M = 12;
    p.efConstruction = 60;
    p.ef = 64;
    p.threads = 1;
    p.indexCache = dir.path().string();
    p.indexSubsample = s;
    p.indexSubsampleFraction = fraction;
    return p;
}

SubsamplePlan plan(IndexSubsample method, std::int64_t m, std::uint64_t seed = kSubsampleSeed) {
    SubsamplePlan p;
    p.method = method;
    p.points = m;
    p.seed = seed;
    return p;
}

// Mean over the queries of (distance to the nearest chosen point − distance to the nearest point).
double nearestError(const std::vector<float>& x, int d, const std::vector<std::int64_t>& picks,
                    const std::vector<float>& q) {
    const std::int64_t n = std::int64_t(x.size()) / d;
    std::vector<float> sub;
    for (std::int64_t i : picks) sub.insert(sub.end(), x.begin() + i * d, x.begin() + (i + 1) * d);
    ExactIndex all, part;
    all.build(x.data(), n, d, {});
    part.build(sub.data(), std::int64_t(picks.size()), d, picks);
    const Knn a = search(all, q, 1), b = search(part, q, 1);
    double e = 0;
    for (std::size_t i = 0; i < a.dist.size(); ++i) {
        EXPECT_GE(b.dist[i], a.dist[i]); // a subset is never nearer
        e += std::sqrt(double(b.dist[i])) - std::sqrt(double(a.dist[i]));
    }
    return e / double(a.dist.size());
}

TEST(IndexSubsample, PicksAreDistinctAscendingPointsOfTheTargetCount) {
    const int d = 8;
    const std::int64_t n = 3000;
    const auto x = clusteredPoints(n, d, 10, 3);
    for (IndexSubsample method : {IndexSubsample::Random, IndexSubsample::KMeans}) {
        const auto picks = chooseSubsample(x.data(), n, d, plan(method, 600));
        SCOPED_TRACE(std::string(indexSubsampleName(method)));
        EXPECT_TRUE(std::is_sorted(picks.begin(), picks.end()));
        EXPECT_EQ(std::set<std::int64_t>(picks.begin(), picks.end()).size(), picks.size());
        ASSERT_FALSE(picks.empty());
        EXPECT_GE(picks.front(), 0);
        EXPECT_LT(picks.back(), n);
        if (method == IndexSubsample::Random) EXPECT_EQ(picks.size(), 600u);
        else EXPECT_GE(picks.size(), 590u); // k-means: an empty cluster gives no medoid
        EXPECT_LE(picks.size(), 600u);
    }
}

TEST(IndexSubsample, KMeansMedoidsAreTheSameForASeedAndTwoLevelAboveTheFlatLimit) {
    const int d = 6;
    const std::int64_t n = 12000;
    const auto x = clusteredPoints(n, d, 20, 5);
    for (std::int64_t m : {std::int64_t(500), kFlatKMeansMax + 1000}) {
        SCOPED_TRACE(m);
        const auto a = chooseSubsample(x.data(), n, d, plan(IndexSubsample::KMeans, m, 7));
        const auto b = chooseSubsample(x.data(), n, d, plan(IndexSubsample::KMeans, m, 7));
        const auto c = chooseSubsample(x.data(), n, d, plan(IndexSubsample::KMeans, m, 8));
        EXPECT_EQ(a, b);
        EXPECT_NE(a, c);
        EXPECT_GE(double(a.size()), 0.97 * double(m));
        EXPECT_LE(a.size(), std::size_t(m));
    }
}

TEST(IndexSubsample, ErrorAgainstExactSearchGrowsAsTheSubsampleShrinks) {
    const int d = 8;
    const std::int64_t n = 4000;
    const auto x = clusteredPoints(n, d, 10, 11);
    const auto q = interpolatedQueries(x, d, 400, 12);
    for (IndexSubsample method : {IndexSubsample::Random, IndexSubsample::KMeans}) {
        SCOPED_TRACE(std::string(indexSubsampleName(method)));
        double previous = 0;
        for (std::int64_t m : {n, n / 2, n / 4, n / 10, n / 40}) {
            const double e = nearestError(x, d, chooseSubsample(x.data(), n, d, plan(method, m)), q);
            if (m == n) EXPECT_EQ(e, 0.0);
            else EXPECT_GT(e, previous) << "M = " << m;
            previous = e;
        }
    }
    // Not asserted: that medoids beat a random draw of the same size. On these Gaussian clusters
    // in 8-D they do not (M = N/10: 0.119 against 0.116); src/ann/README.md has the phantom's numbers.
}

TEST(IndexSubsample, AutoKeepsTheFullIndexUpToItsThreshold) {
    FullDataParams p = FullDataParams::defaults();
    EXPECT_EQ(p.indexSubsample, IndexSubsample::Auto);
    EXPECT_EQ(FullDataParams::reference().indexSubsample, IndexSubsample::Off);
    EXPECT_FALSE(planSubsample(p, kAutoSubsampleAbove).active());
    const SubsamplePlan big = planSubsample(p, kAutoSubsampleAbove + 1);
    EXPECT_EQ(big.method, kAutoMethod);
    EXPECT_EQ(big.points, std::llround(p.indexSubsampleFraction * double(kAutoSubsampleAbove + 1)));
    p.indexSubsample = IndexSubsample::Random;
    p.indexSubsampleFraction = 1.0;
    EXPECT_FALSE(planSubsample(p, 1000).active()); // M = N is the full index
    p.indexSubsampleFraction = 0.1;
    EXPECT_EQ(planSubsample(p, 1000).points, 100);
    p.indexSubsample = IndexSubsample::Off;
    EXPECT_FALSE(planSubsample(p, 100'000'000).active());
}

TEST(IndexSubsample, AFractionOfOneIsTheFullIndex) {
    TempDir dir;
    const Volume vol = makeVolume(1);
    const auto q = interpolatedQueries(std::vector<float>(vol.values().begin(), vol.values().end()), vol.dims(), 300, 2);
    IndexCache a, b;
    const IndexCacheResult full = a.lookup(vol, params(IndexSubsample::Off, 0.25, dir));
    const IndexCacheResult same = b.lookup(vol, params(IndexSubsample::KMeans, 1.0, dir));
    EXPECT_FALSE(same.subsample.active());
    EXPECT_EQ(same.key, full.key);
    EXPECT_EQ(same.source->representatives(), full.source->representatives());
    EXPECT_EQ(search(*same.index, q, 4).labels, search(*full.index, q, 4).labels);
}

TEST(IndexSubsample, TheIndexHoldsRealVoxelsAndIsKeyedApart) {
    TempDir dir;
    const Volume vol = makeVolume(2);
    IndexCache cache;
    const IndexCacheResult full = cache.lookup(vol, params(IndexSubsample::Off, 0.25, dir));
    for (IndexSubsample method : {IndexSubsample::Random, IndexSubsample::KMeans}) {
        SCOPED_TRACE(std::string(indexSubsampleName(method)));
        const auto p = params(method, 0.2, dir);
        const IndexCacheResult r = cache.lookup(vol, p);
        ASSERT_TRUE(r.subsample.active());
        EXPECT_FALSE(r.loaded);
        EXPECT_NE(r.key, full.key);
        const VoxelIndexSource& s = *r.source;
        EXPECT_EQ(s.fullUniqueCount(), full.source->uniqueCount());
        EXPECT_LE(s.uniqueCount(), r.subsample.points);
        EXPECT_GE(double(s.uniqueCount()), 0.95 * double(r.subsample.points));
        EXPECT_EQ(r.index->labels(), s.representatives());
        // Every index point is a voxel: its own values find it at distance 0, and its group's
        // members are those of the full analysis.
        const auto own = s.gatherUnique(vol);
        const Knn self = search(*r.index, own, 1);
        for (std::int64_t g = 0; g < s.uniqueCount(); ++g) {
            const std::int64_t label = s.representatives()[std::size_t(g)];
            ASSERT_GE(full.source->groupOf(label), 0) << label;
            EXPECT_EQ(self.dist[std::size_t(g)], 0.f);
            const auto a = s.groupMembers(g), b = full.source->members(label);
            EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end()));
        }
        // A new process loads the same points from the file.
        IndexCache other;
        const IndexCacheResult again = other.lookup(vol, p);
        EXPECT_TRUE(again.loaded) << again.note;
        EXPECT_EQ(again.key, r.key);
        EXPECT_EQ(again.source->representatives(), s.representatives());
        EXPECT_EQ(again.source->fullUniqueCount(), s.fullUniqueCount());
    }
}

TEST(IndexSubsample, SubsetRefusesGroupsOutOfRangeOrOrder) {
    const Volume vol = makeVolume(3);
    const VoxelIndexSource s = VoxelIndexSource::fromVolume(vol);
    EXPECT_THROW((void)s.subset({2, 1}), std::invalid_argument);
    EXPECT_THROW((void)s.subset({0, s.uniqueCount()}), std::invalid_argument);
    EXPECT_THROW((void)s.subset({-1}), std::invalid_argument);
    const VoxelIndexSource t = s.subset({0, 5});
    EXPECT_EQ(t.uniqueCount(), 2);
    EXPECT_EQ(t.representatives()[1], s.representatives()[5]);
    EXPECT_TRUE(t.members(s.representatives()[1]).empty()); // left out: in no group
}

} // namespace
} // namespace mvr::ann
