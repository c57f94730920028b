#pragma once
// What the three faiss backends share: ownership of one faiss::Index, a single batched search call
// (faiss parallelises over queries itself; calling it from our own OpenMP loop nests thread pools
// and is ~10× slower, measured), chunked adds for progress, and write_index/read_index payloads.
#include "ann/NeighborIndex.h"

#include <memory>

namespace faiss {
struct Index;
}

namespace mvr::ann {

class FaissIndexBase : public NeighborIndex {
public:
    ~FaissIndexBase() override;
    // Threads faiss may use while training/adding; 0 = all cores.
    void setBuildThreads(int threads) { buildThreads_ = threads; }

protected:
    explicit FaissIndexBase(int buildThreads); // out of line: ~unique_ptr<faiss::Index> needs the type

    // Adds n points in ~1 % chunks (faiss has no progress callback) with the build thread count.
    void addChunked(faiss::Index& index, const float* data, std::int64_t n, int d, const ProgressFn& progress) const;
    // Applies search-time parameters to a freshly built or loaded index.
    virtual void applySearchParams(faiss::Index& index) const = 0;
    // Throws if a loaded index is not of the backend's type.
    virtual void checkLoaded(const faiss::Index& index) const = 0;
    // Wraps up after build: applies search params and takes ownership.
    void adopt(std::unique_ptr<faiss::Index> index);

    void searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                    int threads) const override;
    void writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const override;
    void readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) override;
    std::size_t implMemoryBytes() const override;
    void clearImpl() override;

    faiss::Index* index() const { return index_.get(); }
    int buildThreads() const { return buildThreads_; }

private:
    std::unique_ptr<faiss::Index> index_;
    int buildThreads_;
};

// Sets the OpenMP thread count of the calling thread for a scope (faiss reads omp_get_max_threads).
class OmpThreadsScope {
public:
    explicit OmpThreadsScope(int threads);
    ~OmpThreadsScope();
    OmpThreadsScope(const OmpThreadsScope&) = delete;
    OmpThreadsScope& operator=(const OmpThreadsScope&) = delete;

private:
    int previous_;
};

} // namespace mvr::ann
