// Contract tests run against every backend through the factory.
#include "AnnTestData.h"
#include "ann/FaissIvfIndex.h"
#include "ann/HnswIndex.h"
#include "ann/IndexFile.h"
#include "ann/NeighborIndexFactory.h"
#include "ann/ThreadCount.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <fstream>

namespace mvr::ann {
namespace {

using namespace test;

FullDataParams paramsFor(AnnBackend b) {
    FullDataParams p;
    p.backend = b;
    p.M = 12;
    p.efConstruction = 64;
    p.ef = 32;
    p.nlist = 16;
    p.nprobe = 4;
    p.flannTrees = 4;
    p.flannChecks = 64;
    p.threads = 1;
    return p;
}

std::string backendParamName(const ::testing::TestParamInfo<AnnBackend>& info) {
    std::string s(annBackendName(info.param));
    for (auto& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

class AnnBackendContract : public ::testing::TestWithParam<AnnBackend> {};

TEST_P(AnnBackendContract, FactoryGivesTheRequestedBackend) {
    auto index = makeNeighborIndex(paramsFor(GetParam()));
    EXPECT_EQ(index->backend(), GetParam());
    EXPECT_NE(index->name().find(std::string(annBackendName(GetParam()))), std::string::npos) << index->name();
}

TEST_P(AnnBackendContract, MoreNeighboursThanPointsGivesMinusOneNeverAnIndex) {
    auto index = makeNeighborIndex(paramsFor(GetParam()));
    const auto x = clusteredPoints(6, 4, 2, 5);
    index->build(x.data(), 6, 4, {100, 101, 102, 103, 104, 105});
    const auto q = interpolatedQueries(x, 4, 20, 6);
    const int k = 9;
    const Knn r = search(*index, q, k);
    for (std::size_t i = 0; i < 20; ++i) {
        int found = 0;
        for (int j = 0; j < k; ++j) {
            const std::int64_t l = r.labels[i * k + j];
            const float dd = r.dist[i * k + j];
            if (l >= 0) {
                EXPECT_EQ(found, j) << "missing results must come last";
                EXPECT_GE(l, 100);
                EXPECT_LE(l, 105);
                EXPECT_TRUE(std::isfinite(dd));
                if (j > 0 && r.labels[i * k + j - 1] >= 0) {
                    EXPECT_LE(r.dist[i * k + j - 1], dd);
                }
                ++found;
            } else {
                EXPECT_EQ(l, -1);
                EXPECT_TRUE(std::isinf(dd) && dd > 0);
            }
        }
        EXPECT_LE(found, 6);
        EXPECT_GE(found, 1);
    }
    // The last three can never be filled.
    for (std::size_t i = 0; i < 20; ++i)
        for (int j = 6; j < k; ++j) EXPECT_EQ(r.labels[i * k + j], -1);
}

TEST_P(AnnBackendContract, SaveThenLoadSearchesIdentically) {
    TempDir dir;
    const auto x = clusteredPoints(3000, 8, 8, 21);
    const auto q = interpolatedQueries(x, 8, 300, 22);
    std::vector<std::int64_t> labels(3000);
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = std::int64_t(i) * 3 + 7;
    auto a = makeNeighborIndex(paramsFor(GetParam()));
    a->build(x.data(), 3000, 8, labels);
    const Knn before = search(*a, q, 5);
    const auto file = dir.path() / "index.mvrann";
    a->save(file, 1234);
    EXPECT_EQ(IndexFile::peek(file).key, 1234u);
    // No temporary left behind.
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
    EXPECT_EQ(files, 1);

    auto b = makeNeighborIndex(paramsFor(GetParam()));
    b->load(file);
    EXPECT_EQ(b->size(), 3000);
    EXPECT_EQ(b->dims(), 8);
    EXPECT_EQ(b->labels(), labels);
    const Knn after = search(*b, q, 5);
    EXPECT_EQ(after.labels, before.labels);
    EXPECT_EQ(after.dist, before.dist);
    EXPECT_GT(b->memoryBytes(), std::size_t(3000 * 8 * 4));
}

// buildRows (the index over some rows of a larger table, as IndexCache builds over a volume's
// representatives) answers exactly as build over the gathered rows, and names the point (its
// position in `rows`) that is not finite.
TEST_P(AnnBackendContract, BuildOverRowsOfATableEqualsBuildOverTheGatheredRows) {
    const int d = 8;
    const auto table = clusteredPoints(5000, d, 8, 31);
    std::vector<std::int64_t> rows;
    for (std::int64_t r = 4999; r >= 0; r -= 3) rows.push_back(r); // every third row, descending
    std::vector<float> gathered;
    for (const std::int64_t r : rows)
        gathered.insert(gathered.end(), table.begin() + r * d, table.begin() + (r + 1) * d);
    std::vector<std::int64_t> labels(rows.size());
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = rows[i] * 10 + 1;
    const auto q = interpolatedQueries(gathered, d, 300, 32);
    auto a = makeNeighborIndex(paramsFor(GetParam()));
    a->build(gathered.data(), std::int64_t(rows.size()), d, labels);
    auto b = makeNeighborIndex(paramsFor(GetParam()));
    b->buildRows(table.data(), rows, d, labels);
    EXPECT_EQ(b->size(), std::int64_t(rows.size()));
    EXPECT_EQ(b->labels(), labels);
    const Knn x = search(*a, q, 6), y = search(*b, q, 6);
    // Every answer is a row of the table at its true distance (label → row: (label − 1) / 10).
    for (std::size_t i = 0; i < y.labels.size(); ++i) {
        ASSERT_GE(y.labels[i], 1);
        const std::int64_t row = (y.labels[i] - 1) / 10;
        double s2 = 0.0;
        for (int j = 0; j < d; ++j) {
            const double t = double(q[i / 6 * d + std::size_t(j)]) - double(table[std::size_t(row * d + j)]);
            s2 += t * t;
        }
        EXPECT_NEAR(y.dist[i], s2, 1e-4 * (1.0 + s2)) << i;
    }
    // FLANN 1.9 shuffles with std::random_device: two of its builds differ, whatever the seed.
    if (GetParam() != AnnBackend::Flann) {
        EXPECT_EQ(y.labels, x.labels);
        EXPECT_EQ(y.dist, x.dist);
    }

    auto bad = table;
    bad[std::size_t(rows[41]) * d + 5] = std::nanf("");
    auto c = makeNeighborIndex(paramsFor(GetParam()));
    try {
        c->buildRows(bad.data(), rows, d, {});
        ADD_FAILURE() << "accepted a NaN row";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("point 41, value 5"), std::string::npos) << e.what();
    }
}

TEST_P(AnnBackendContract, LoadRejectsOtherBackendsAndOtherBuildParameters) {
    TempDir dir;
    const auto x = clusteredPoints(500, 4, 4, 31);
    auto a = makeNeighborIndex(paramsFor(GetParam()));
    a->build(x.data(), 500, 4, {});
    const auto file = dir.path() / "i.mvrann";
    a->save(file);
    for (AnnBackend other : {AnnBackend::Hnsw, AnnBackend::FaissIvf, AnnBackend::FaissHnsw, AnnBackend::FaissFlat,
                             AnnBackend::Flann, AnnBackend::Exact, AnnBackend::KdTree}) {
        if (other == GetParam()) continue;
        auto b = makeNeighborIndex(paramsFor(other));
        EXPECT_THROW(b->load(file), std::runtime_error) << annBackendName(other);
        EXPECT_FALSE(b->built());
    }
    FullDataParams changed = paramsFor(GetParam());
    changed.M = 20;
    changed.efConstruction = 100;
    changed.nlist = 8;
    changed.flannTrees = 2;
    auto c = makeNeighborIndex(changed);
    if (c->buildParams() != a->buildParams()) {
        EXPECT_THROW(c->load(file), std::runtime_error);
    }
}

TEST_P(AnnBackendContract, LoadRejectsTruncatedAndCorruptFilesAndKeepsItsContents) {
    TempDir dir;
    const auto x = clusteredPoints(800, 4, 4, 41);
    auto a = makeNeighborIndex(paramsFor(GetParam()));
    a->build(x.data(), 800, 4, {});
    const auto file = dir.path() / "i.mvrann";
    a->save(file);
    const auto size = std::filesystem::file_size(file);
    std::string bytes(size, '\0');
    {
        std::ifstream in(file, std::ios::binary);
        in.read(bytes.data(), std::streamsize(size));
    }
    auto write = [&](const std::string& content) {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(content.data(), std::streamsize(content.size()));
    };
    const auto q = interpolatedQueries(x, 4, 50, 42);
    auto b = makeNeighborIndex(paramsFor(GetParam()));
    b->build(x.data(), 800, 4, {});
    const Knn ref = search(*b, q, 3);
    for (std::size_t cut : {std::size_t(0), std::size_t(5), std::size_t(40), std::size_t(size / 2), std::size_t(size - 1)}) {
        write(bytes.substr(0, cut));
        EXPECT_THROW(b->load(file), std::runtime_error) << "cut at " << cut;
    }
    for (std::size_t at : {std::size_t(3), std::size_t(20), std::size_t(size / 2), std::size_t(size - 1)}) {
        std::string bad = bytes;
        bad[at] = char(bad[at] ^ 0x5A);
        write(bad);
        EXPECT_THROW(b->load(file), std::runtime_error) << "byte " << at;
    }
    write(bytes + "x");
    EXPECT_THROW(b->load(file), std::runtime_error) << "trailing byte";
    // Failed loads left the previously built index in place.
    EXPECT_TRUE(b->built());
    const Knn still = search(*b, q, 3);
    EXPECT_EQ(still.labels, ref.labels);
}

TEST_P(AnnBackendContract, SaveToAnImpossiblePathThrows) {
    TempDir dir;
    const auto x = clusteredPoints(300, 4, 4, 51);
    auto a = makeNeighborIndex(paramsFor(GetParam()));
    a->build(x.data(), 300, 4, {});
    EXPECT_THROW(a->save(dir.path() / "missing-folder" / "i.mvrann"), std::runtime_error);
    std::ofstream(dir.path() / "plain-file") << "x";
    EXPECT_THROW(a->save(dir.path() / "plain-file" / "i.mvrann"), std::runtime_error);
}

TEST_P(AnnBackendContract, NonFiniteBuildDataIsRejectedNamingThePoint) {
    // NaN used to slip through: the exact scan then rejected every later point (k = 1 answered −1).
    for (const float bad : {std::nanf(""), INFINITY, -INFINITY}) {
        auto x = clusteredPoints(200, 4, 4, 52);
        x[std::size_t(37) * 4 + 2] = bad;
        auto a = makeNeighborIndex(paramsFor(GetParam()));
        try {
            a->build(x.data(), 200, 4, {});
            ADD_FAILURE() << "accepted " << bad;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("point 37, value 2"), std::string::npos) << e.what();
        }
    }
}

TEST(IndexFileHeader, APointCountWhoseLabelsWrapAroundIsRejected) {
    // n · 8 bytes of labels wraps to 0 for n = 2⁶¹: a crafted header must not pass the size check.
    TempDir dir;
    const auto file = dir.path() / "crafted.mvrann";
    IndexFileHeader h;
    h.backend = AnnBackend::Exact;
    h.d = 4;
    h.n = std::int64_t(1) << 61;
    h.payloadBytes = 16;
    {
        std::FILE* f = std::fopen(file.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        IndexFile::writeHeader(f, h, file);
        std::fclose(f);
    }
    try {
        IndexFile::peek(file);
        FAIL() << "accepted n = 2^61 with a 16-byte payload";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("payload shorter than its labels"), std::string::npos) << e.what();
    }
}

TEST_P(AnnBackendContract, EmptyIndexSavesLoadsAndAnswersMissing) {
    TempDir dir;
    auto a = makeNeighborIndex(paramsFor(GetParam()));
    a->build(nullptr, 0, 5, {});
    const auto file = dir.path() / "e.mvrann";
    a->save(file);
    auto b = makeNeighborIndex(paramsFor(GetParam()));
    b->load(file);
    const std::vector<float> q(10, 0.5f);
    const Knn r = search(*b, q, 3);
    EXPECT_EQ(r.labels, std::vector<std::int64_t>(6, -1));
}

TEST_P(AnnBackendContract, BuildReportsProgressToOne) {
    auto index = makeNeighborIndex(paramsFor(GetParam()));
    const auto x = clusteredPoints(20000, 4, 8, 61);
    std::vector<std::pair<double, std::string>> calls;
    index->build(x.data(), 20000, 4, {}, [&](double f, const std::string& stage) { calls.emplace_back(f, stage); });
    ASSERT_FALSE(calls.empty());
    EXPECT_EQ(calls.back().first, 1.0);
    for (std::size_t i = 1; i < calls.size(); ++i)
        if (calls[i].second == calls[i - 1].second) {
            EXPECT_GE(calls[i].first, calls[i - 1].first);
        }
    // Backends that add point by point (all but FLANN, whose library has no hook) report each percent.
    if (GetParam() != AnnBackend::Flann) {
        std::size_t adds = 0;
        for (const auto& c : calls) adds += c.second == "add" || c.second == "copy" || c.second == "tree";
        EXPECT_GE(adds, 50u);
    }
}

INSTANTIATE_TEST_SUITE_P(Ann, AnnBackendContract,
                         ::testing::Values(AnnBackend::Hnsw, AnnBackend::FaissIvf, AnnBackend::FaissHnsw,
                                           AnnBackend::FaissFlat, AnnBackend::Flann, AnnBackend::Exact,
                                           AnnBackend::KdTree),
                         backendParamName);

TEST(AnnFactory, RejectsOutOfRangeParameters) {
    FullDataParams p;
    p.M = 1;
    EXPECT_THROW(makeNeighborIndex(p), InputError);
    p = {};
    p.backend = AnnBackend::FaissIvf;
    p.nprobe = 0;
    EXPECT_THROW(makeNeighborIndex(p), InputError);
    p = {};
    p.threads = -1;
    EXPECT_THROW(makeNeighborIndex(p), InputError);
}

TEST(AnnFactory, SearchParametersComeFromFullDataParams) {
    FullDataParams p;
    p.ef = 77;
    p.nprobe = 9;
    p.flannChecks = 55;
    p.backend = AnnBackend::Hnsw;
    EXPECT_EQ(makeNeighborIndex(p)->searchParams().ef, 77);
    p.backend = AnnBackend::FaissIvf;
    EXPECT_EQ(makeNeighborIndex(p)->searchParams().nprobe, 9);
    p.backend = AnnBackend::FaissHnsw;
    EXPECT_EQ(makeNeighborIndex(p)->searchParams().ef, 77);
    p.backend = AnnBackend::Flann;
    EXPECT_EQ(makeNeighborIndex(p)->searchParams().checks, 55);
}

TEST(AnnThreads, ZeroMeansAllCores) {
    EXPECT_EQ(resolveThreads(0), omp_get_max_threads());
    EXPECT_EQ(resolveThreads(3), 3);
}

} // namespace
} // namespace mvr::ann
