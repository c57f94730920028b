// Recall of every approximate backend against ExactIndex on seeded clustered data (N = 5000,
// D = 16 and D = 3, 2000 interpolated queries, k = 10). Thresholds were measured on this data and
// set with margin; the measured values and throughputs are printed for the record.
#include "AnnTestData.h"
#include "ann/ExactIndex.h"
#include "ann/FaissFlatIndex.h"
#include "ann/FaissHnswIndex.h"
#include "ann/FaissIvfIndex.h"
#include "ann/FlannIndex.h"
#include "ann/HnswIndex.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>

namespace mvr::ann {
namespace {

using namespace test;

constexpr std::int64_t kN = 5000;
constexpr std::int64_t kQ = 2000;
constexpr int kK = 10;

struct DataSet {
    int d;
    std::vector<float> x, q;
    Knn truth;
};

const DataSet& dataSet(int d) {
    static std::map<int, DataSet> sets;
    auto it = sets.find(d);
    if (it == sets.end()) {
        DataSet s;
        s.d = d;
        s.x = clusteredPoints(kN, d, 16, 1000 + d);
        s.q = interpolatedQueries(s.x, d, kQ, 2000 + d);
        ExactIndex exact;
        exact.build(s.x.data(), kN, d, {});
        s.truth = search(exact, s.q, kK);
        it = sets.emplace(d, std::move(s)).first;
    }
    return it->second;
}

struct Measured {
    double r1, r10, qps, buildSeconds;
};

Measured measure(NeighborIndex& index, int d, bool build = true) {
    const DataSet& s = dataSet(d);
    double buildSeconds = 0;
    if (build) {
        const auto t0 = std::chrono::steady_clock::now();
        index.build(s.x.data(), kN, d, {});
        buildSeconds = secondsSince(t0);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Knn got = search(index, s.q, kK, 2);
    const double t = secondsSince(t0);
    const Measured m{recallAt1(s.truth, got, kK), recall(s.truth, got, kK), double(kQ) / t, buildSeconds};
    std::printf("[ recall ] %-34s D=%-3d N=%lld Q=%lld recall@1=%.4f recall@10=%.4f %.0f q/s (2 threads) build %.3f s\n",
                index.name().c_str(), d, static_cast<long long>(kN), static_cast<long long>(kQ), m.r1, m.r10, m.qps,
                m.buildSeconds);
    return m;
}

TEST(HnswRecall, M16EfC200Ef64) {
    for (int d : {16, 3}) {
        HnswIndex index(16, 200, 64, 1);
        const Measured m = measure(index, d);
        EXPECT_GE(m.r1, 0.95) << "D " << d;
        EXPECT_GE(m.r10, 0.95) << "D " << d;
    }
}

TEST(HnswRecall, ReferencePresetEf8IsLowerButSane) {
    // The reference plugin's M 16 / efC 32 / ef 8 (docs/decisions.md D7), for comparison.
    HnswIndex index(16, 32, 8, 1);
    const Measured m = measure(index, 16);
    EXPECT_GE(m.r1, 0.70);
}

TEST(HnswRecall, ParallelBuildKeepsRecall) {
    HnswIndex index(16, 200, 64, 2);
    const Measured m = measure(index, 16);
    EXPECT_GE(m.r1, 0.95);
    EXPECT_GE(m.r10, 0.95);
}

TEST(FaissIvfRecall, NprobeIsReallyApplied) {
    FaissIvfIndex index(64, 64, 2);
    const Measured all = measure(index, 16);
    EXPECT_EQ(index.effectiveNlist(), 64);
    EXPECT_GE(all.r1, 0.99); // nprobe = nlist visits every list: exact up to float rounding
    EXPECT_GE(all.r10, 0.99);
    index.setNprobe(1); // faiss's default, which the reference plugin left in force (docs/decisions.md D23)
    const Measured one = measure(index, 16, false);
    EXPECT_LT(one.r10, all.r10 - 0.1);
    EXPECT_LT(one.r10, 0.9);
    index.setNprobe(8);
    const Measured eight = measure(index, 16, false);
    EXPECT_GT(eight.r10, one.r10);
}

TEST(FaissIvfRecall, NlistIsCappedSoEveryListIsTrained) {
    FaissIvfIndex index(1024, 32, 2);
    const Measured m = measure(index, 16);
    EXPECT_EQ(index.effectiveNlist(), int(kN / FaissIvfIndex::kMinPointsPerList));
    EXPECT_GE(m.r10, 0.5);
}

TEST(FaissHnswRecall, M16EfC200Ef64) {
    FaissHnswIndex index(16, 200, 64, 2);
    const Measured m = measure(index, 16);
    EXPECT_GE(m.r1, 0.95);
    EXPECT_GE(m.r10, 0.95);
}

TEST(FaissFlatRecall, IsExactUpToRounding) {
    FaissFlatIndex index(2);
    const Measured m = measure(index, 16);
    EXPECT_GE(m.r1, 0.995);
    EXPECT_GE(m.r10, 0.995);
}

TEST(FlannRecall, EightTrees128Checks) {
    for (int d : {16, 3}) {
        FlannIndex index(8, 128);
        const Measured m = measure(index, d);
        EXPECT_GE(m.r1, d == 3 ? 0.95 : 0.80) << "D " << d;
        EXPECT_GE(m.r10, d == 3 ? 0.95 : 0.70) << "D " << d;
    }
}

TEST(FlannRecall, MoreChecksMoreRecall) {
    FlannIndex index(8, 16);
    const Measured few = measure(index, 16);
    index.setChecks(512);
    const Measured many = measure(index, 16, false);
    EXPECT_GT(many.r10, few.r10);
}

TEST(ExactRecall, ThroughputForTheRecord) {
    ExactIndex index;
    const Measured m = measure(index, 16);
    EXPECT_EQ(m.r1, 1.0);
    EXPECT_EQ(m.r10, 1.0);
}

} // namespace
} // namespace mvr::ann
