#pragma once
// hnswlib 0.6.2 HierarchicalNSW<float> with L2Space (squared Euclidean) — mvr's default backend.
//
// Determinism: the default build (buildThreads 0 or 1) is serial and deterministic (points are
// inserted in order and the level generator has a fixed seed), so two builds of the same data
// search identically and two fresh caches give the same image. Only an explicit buildThreads ≥ 2
// builds on threads: insertion order then depends on scheduling and the graph differs from run to
// run, and buildParams() (so the cache key) says ";build=threaded" (hnswlib supports concurrent
// addPoint; concurrent add and search it does not, and we never do that). The cost of the serial
// default is measured in src/ann/README.md.
// `ef` is a search-time parameter hnswlib does not store in its files; it is re-applied after load.
#include "ann/NeighborIndex.h"

#include <functional>
#include <memory>

namespace mvr::ann {

class HnswIndex final : public NeighborIndex {
public:
    static constexpr std::uint64_t kSeed = 100; // hnswlib's default level-generator seed

    explicit HnswIndex(int M = 16, int efConstruction = 200, int ef = 32, int buildThreads = 1);
    ~HnswIndex() override;

    AnnBackend backend() const override { return AnnBackend::Hnsw; }
    std::string buildParams() const override;

    void setSearchParams(const SearchParams& p) override {
        setEf(p.ef);
        librarySearch_ = p.librarySearch;
    }
    SearchParams searchParams() const override;
    void setEf(int ef);
    int ef() const { return ef_; }
    // 0 or 1 = the deterministic serial build; N ≥ 2 = a threaded build on N threads (not
    // reproducible; marked in buildParams, so cached apart).
    void setBuildThreads(int threads) { buildThreads_ = threads; }
    int buildThreads() const { return buildThreads_; }
    int effectiveBuildThreads() const; // 1 for 0 and 1
    // Searches with hnswlib's own searchKnn instead of mvr's scratch-buffer search (HnswSearch.h):
    // the same results, slower (shared atomic counters, a mutex and allocations per query). Kept
    // as the oracle the faster path is tested against.
    void setLibrarySearch(bool on) { librarySearch_ = on; }
    bool librarySearch() const { return librarySearch_; }
    // Points no layer-0 path (directed links) from the top-level entry point reaches. hnswlib's
    // neighbour heuristic drops most links between tight clusters, so layer 0 can split into
    // components that only the upper layers connect: a search whose descent lands in the wrong
    // one never leaves it, whatever its ef. A diagnostic (bench-full prints it).
    std::int64_t unreachableFromEntry() const;
    // After a build, points unreachable from the entry point are linked in (HnswIndexRelink.h), so
    // unreachableFromEntry() is 0; on by default, part of the build parameters (the cache key).
    // Off only to measure what it gains (HnswIndexTest.cpp).
    void setRelinkUnreachable(bool on) { relink_ = on; }
    bool relinksUnreachable() const { return relink_; }
    // Links the last build added (0 after a load: the file holds the re-linked graph).
    std::int64_t relinkedLinks() const { return relinked_; }

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    // hnswlib copies every point it adds: added straight from the rows, no gathered copy.
    void buildRowsImpl(const float* base, const std::int64_t* rows, std::int64_t n, int d,
                       const ProgressFn& progress) override;
    void searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                    int threads) const override;
    void writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const override;
    void readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) override;
    std::size_t implMemoryBytes() const override;
    void clearImpl() override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    void searchLibrary(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                       int threads) const;
    // Builds the graph from point(0 … n−1) (hnswlib copies each point as it is added).
    void addPoints(std::int64_t n, int d, const ProgressFn& progress,
                   const std::function<const float*(std::int64_t)>& point);

    int M_, efConstruction_, ef_, buildThreads_;
    bool librarySearch_ = false;
    bool relink_ = true;
    std::int64_t relinked_ = 0;
};

} // namespace mvr::ann
