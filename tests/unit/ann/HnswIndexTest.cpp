#include "AnnTestData.h"
#include "ann/HnswIndex.h"
#include "ann/NeighborIndexFactory.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <fstream>
#include <iterator>

namespace mvr::ann {
namespace {

using namespace test;

TEST(HnswIndex, SingleThreadedBuildsAreDeterministic) {
    const auto x = clusteredPoints(4000, 16, 10, 71);
    const auto q = interpolatedQueries(x, 16, 500, 72);
    HnswIndex a(16, 100, 16, 1), b(16, 100, 16, 1);
    a.build(x.data(), 4000, 16, {});
    b.build(x.data(), 4000, 16, {});
    const Knn ra = search(a, q, 8, 2), rb = search(b, q, 8, 1);
    EXPECT_EQ(ra.labels, rb.labels);
    EXPECT_EQ(ra.dist, rb.dist);
}

// Issue 21 finding 7: two fresh builds with the default settings (threads 0 = all cores) gave
// different graphs, so two fresh caches of the same key gave different full-mode images. The
// default build is serial now: the saved files are byte for byte the same. A threaded build is
// asked for explicitly and its cache key says so.
TEST(HnswIndex, DefaultBuildIsReproducibleAndThreadedBuildsAreKeyedApart) {
    const FullDataParams def = FullDataParams::defaults();
    ASSERT_EQ(def.threads, 0);
    const std::int64_t n = 6000;
    const auto x = clusteredPoints(n, 8, 12, 91);
    std::vector<std::int64_t> labels(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) labels[std::size_t(i)] = i;
    TempDir dir;
    std::string bytes[2];
    for (int r = 0; r < 2; ++r) {
        const auto index = makeNeighborIndex(def);
        index->build(x.data(), n, 8, labels);
        const auto file = dir.path() / ("b" + std::to_string(r) + ".mvrann");
        index->save(file, 1);
        std::ifstream in(file, std::ios::binary);
        bytes[r].assign(std::istreambuf_iterator<char>(in), {});
    }
    ASSERT_FALSE(bytes[0].empty());
    EXPECT_TRUE(bytes[0] == bytes[1]) << "two default builds of the same data differ";
    const auto serial = makeNeighborIndex(def);
    FullDataParams threaded = def;
    threaded.threads = 2;
    const auto t = makeNeighborIndex(threaded);
    EXPECT_EQ(serial->buildParams().find("threaded"), std::string::npos) << serial->buildParams();
    EXPECT_NE(t->buildParams(), serial->buildParams());
    EXPECT_NE(t->buildParams().find("build=threaded"), std::string::npos) << t->buildParams();
}

TEST(HnswIndex, UnreachableCountsLayerZeroComponentsTheEntryPointCannotReach) {
    // One spread-out cloud: layer 0 is connected.
    const auto uniform = clusteredPoints(3000, 4, 1, 81, 1.0);
    HnswIndex a(8, 64, 16, 1);
    a.build(uniform.data(), 3000, 4, {});
    EXPECT_EQ(a.unreachableFromEntry(), 0);
    // Tight clusters far apart: the neighbour heuristic keeps almost no links between them, so
    // layer 0 splits (deterministic: a serial build).
    const auto tight = clusteredPoints(3000, 4, 6, 82, 0.001);
    HnswIndex b(4, 32, 16, 1);
    b.setRelinkUnreachable(false); // the raw hnswlib graph (the re-link is tested below)
    b.build(tight.data(), 3000, 4, {});
    EXPECT_GT(b.unreachableFromEntry(), 0);
    EXPECT_LT(b.unreachableFromEntry(), 3000);
    HnswIndex empty;
    EXPECT_EQ(empty.unreachableFromEntry(), 0);
}

TEST(HnswIndex, RelinkingMakesEveryPointReachableAndCostsNoRecall) {
    // Tight clusters far apart with M = 4 (as above): layer 0 falls apart. Recall against exact
    // search (naiveKnn) of the points themselves and of interpolated queries, with and without the
    // re-link (HnswIndexRelink.h), on the same serial build.
    const int d = 4, k = 8;
    const std::int64_t n = 3000;
    const auto x = clusteredPoints(n, d, 6, 82, 0.001);
    std::vector<std::int64_t> labels(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) labels[std::size_t(i)] = i;
    const std::vector<float> self(x.begin(), x.begin() + 1500 * d); // the first 1500 points as queries
    const std::vector<float> mixed = interpolatedQueries(x, d, 1500, 83);
    HnswIndex off(4, 32, 16, 1), on(4, 32, 16, 1);
    off.setRelinkUnreachable(false);
    off.build(x.data(), n, d, {});
    on.build(x.data(), n, d, {});
    EXPECT_NE(off.buildParams(), on.buildParams()); // different graphs, different cache keys
    const std::int64_t before = off.unreachableFromEntry();
    ASSERT_GT(before, 0);
    EXPECT_EQ(on.unreachableFromEntry(), 0);
    EXPECT_GT(on.relinkedLinks(), 0);
    EXPECT_LE(on.relinkedLinks(), 2 * before); // at most two links per unreachable point
    for (const std::vector<float>* q : {&self, &mixed}) {
        const Knn truth = naiveKnn(x, labels, d, *q, k);
        const double rOff = recall(truth, search(off, *q, k, 1), k), rOn = recall(truth, search(on, *q, k, 1), k);
        std::printf("%s queries: recall@%d %.4f without the re-link (%lld of %lld points unreachable), %.4f with it "
                    "(%lld links added)\n",
                    q == &self ? "self" : "interpolated", k, rOff, (long long)before, (long long)n, rOn,
                    (long long)on.relinkedLinks());
        EXPECT_GE(rOn, rOff - 1e-12);
    }
    // Deterministic, and the re-linked graph survives a save/load unchanged.
    HnswIndex again(4, 32, 16, 1);
    again.build(x.data(), n, d, {});
    EXPECT_EQ(search(again, mixed, k, 1).labels, search(on, mixed, k, 1).labels);
    TempDir dir;
    on.save(dir.path() / "r.mvrann");
    HnswIndex loaded(4, 32, 16, 1);
    loaded.load(dir.path() / "r.mvrann");
    EXPECT_EQ(loaded.unreachableFromEntry(), 0);
    EXPECT_EQ(search(loaded, mixed, k, 1).labels, search(on, mixed, k, 1).labels);
}

TEST(HnswIndex, EfIsNotStoredInTheFileAndIsReappliedAfterLoad) {
    TempDir dir;
    const auto x = clusteredPoints(3000, 8, 8, 73);
    const auto q = interpolatedQueries(x, 8, 400, 74);
    HnswIndex a(16, 100, 64, 1);
    a.build(x.data(), 3000, 8, {});
    a.save(dir.path() / "h.mvrann");
    HnswIndex b(16, 100, 4, 1);
    b.load(dir.path() / "h.mvrann");
    EXPECT_EQ(b.ef(), 4);
    a.setEf(4);
    EXPECT_EQ(search(b, q, 4).labels, search(a, q, 4).labels);
    b.setEf(64);
    a.setEf(64);
    EXPECT_EQ(search(b, q, 4).labels, search(a, q, 4).labels);
}

TEST(HnswIndex, EfSmallerThanKStillReturnsK) {
    const auto x = clusteredPoints(2000, 4, 4, 75);
    HnswIndex a(8, 50, 2, 1);
    a.build(x.data(), 2000, 4, {});
    const auto q = interpolatedQueries(x, 4, 50, 76);
    const Knn r = search(a, q, 10);
    for (auto l : r.labels) EXPECT_GE(l, 0);
}

// hnswlib's saveIndex writes through an std::ofstream and never reports a failure (docs/decisions.md D8:
// the reference plugin's try/catch could not see it). Simulate a full disk with RLIMIT_FSIZE:
// writes past the limit fail with EFBIG. The save must throw and leave nothing under the name.
TEST(HnswIndex, SaveFailureOnAFullDiskIsReported) {
    TempDir dir;
    const auto x = clusteredPoints(5000, 16, 8, 77);
    HnswIndex a(16, 40, 16, 1);
    a.build(x.data(), 5000, 16, {});
    const auto file = dir.path() / "h.mvrann";

    struct sigaction ignore {}, previous {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGXFSZ, &ignore, &previous);
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit small = old;
    small.rlim_cur = 64 * 1024; // the index is ≈ 1 MB
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string message;
    try {
        a.save(file);
    } catch (const std::runtime_error& e) {
        message = e.what();
    }
    setrlimit(RLIMIT_FSIZE, &old);
    sigaction(SIGXFSZ, &previous, nullptr);

    EXPECT_NE(message.find("hnswlib saveIndex"), std::string::npos) << message;
    EXPECT_FALSE(std::filesystem::exists(file));
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) ADD_FAILURE() << "left behind: " << e.path();
    // With room on the disk the same index saves fine.
    EXPECT_NO_THROW(a.save(file));
}

TEST(HnswIndex, ParallelSearchEqualsSerialSearch) {
    const auto x = clusteredPoints(3000, 16, 8, 79);
    const auto q = interpolatedQueries(x, 16, 1000, 80);
    HnswIndex a(16, 100, 32, 2);
    a.build(x.data(), 3000, 16, {});
    EXPECT_EQ(search(a, q, 5, 1).labels, search(a, q, 5, 2).labels);
}

} // namespace
} // namespace mvr::ann
