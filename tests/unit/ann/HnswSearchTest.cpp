// HnswIndex searches with its own scratch-buffer layer search (ann/HnswSearch.h); it must return
// exactly what hnswlib's searchKnn returns on the same graph (the library path is the oracle).
#include "ann/HnswIndex.h"
#include "ann/SearchParams.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace mvr::ann {
namespace {

TEST(HnswSearch, ReturnsExactlyWhatHnswlibsSearchKnnReturns) {
    const int n = 4000, d = 8;
    std::mt19937 rng(7);
    std::normal_distribution<float> nd(0.f, 1.f);
    std::vector<float> data(std::size_t(n) * d);
    for (int i = 0; i < n; ++i) // clustered, like voxel data: 6 centres
        for (int j = 0; j < d; ++j) data[std::size_t(i * d + j)] = float((i % 6) * (j % 3)) + 0.3f * nd(rng);
    HnswIndex index(16, 100, 8, 1);
    index.build(data.data(), n, d, {});

    const int nq = 500;
    std::vector<float> queries(std::size_t(nq) * d);
    for (float& v : queries) v = 1.5f + 1.5f * nd(rng); // between and inside the clusters
    for (int ef : {1, 8, 12, 40})
        for (int k : {1, 2, 5}) {
            index.setEf(ef);
            std::vector<std::int64_t> fast(std::size_t(nq) * k), lib(fast.size());
            std::vector<float> fastD(fast.size()), libD(fast.size());
            index.setLibrarySearch(false);
            index.search(queries.data(), nq, k, fast.data(), fastD.data(), 2);
            index.setLibrarySearch(true);
            index.search(queries.data(), nq, k, lib.data(), libD.data(), 2);
            EXPECT_EQ(fast, lib) << "ef " << ef << " k " << k;
            EXPECT_EQ(fastD, libD) << "ef " << ef << " k " << k;
        }
}

TEST(HnswSearch, RepeatedCallsReuseScratchWithoutChangingResults) {
    const int n = 600, d = 4;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<float> data(std::size_t(n) * d);
    for (float& v : data) v = u(rng);
    HnswIndex index(8, 40, 16, 1);
    index.build(data.data(), n, d, {});
    std::vector<std::int64_t> first(static_cast<std::size_t>(n)), again(static_cast<std::size_t>(n));
    std::vector<float> dist(static_cast<std::size_t>(n));
    index.search(data.data(), n, 1, first.data(), dist.data(), 2);
    for (int round = 0; round < 3; ++round) {
        index.search(data.data(), n, 1, again.data(), dist.data(), 1 + round % 2);
        EXPECT_EQ(first, again);
    }
    int self = 0; // every stored point finds itself (distinct random points)
    for (int i = 0; i < n; ++i) self += first[std::size_t(i)] == i;
    EXPECT_GE(self, n * 99 / 100);
}

// The reference preset's `librarySearch` reaches the index through SearchParams (the pipeline sets
// search params per search), and the default's switches it back.
TEST(HnswSearch, SearchParamsSelectTheLibrarySearch) {
    HnswIndex index(8, 40, 16, 1);
    index.setSearchParams(SearchParams::from(FullDataParams::reference()));
    EXPECT_TRUE(index.librarySearch());
    EXPECT_TRUE(index.searchParams().librarySearch);
    EXPECT_EQ(index.searchParams().ef, 8);
    index.setSearchParams(SearchParams::from(FullDataParams::defaults()));
    EXPECT_FALSE(index.librarySearch());
    EXPECT_FALSE(index.searchParams().librarySearch);
}

} // namespace
} // namespace mvr::ann
