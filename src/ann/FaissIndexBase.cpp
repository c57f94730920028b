#include "ann/FaissIndexBase.h"

#include "ann/ThreadCount.h"

#include <faiss/Index.h>
#include <faiss/index_io.h>
#include <omp.h>

#include <stdexcept>
#include <type_traits>

namespace mvr::ann {

static_assert(std::is_same_v<faiss::Index::idx_t, std::int64_t>, "faiss labels are written straight into int64 buffers");

OmpThreadsScope::OmpThreadsScope(int threads) : previous_(omp_get_max_threads()) {
    omp_set_num_threads(resolveThreads(threads));
}
OmpThreadsScope::~OmpThreadsScope() { omp_set_num_threads(previous_); }

FaissIndexBase::FaissIndexBase(int buildThreads) : buildThreads_(buildThreads) {}
FaissIndexBase::~FaissIndexBase() = default;

void FaissIndexBase::addChunked(faiss::Index& index, const float* data, std::int64_t n, int d,
                                const ProgressFn& progress) const {
    OmpThreadsScope threads(buildThreads_);
    ProgressReporter report(progress, "add", n);
    const std::int64_t chunk = std::max<std::int64_t>(n / 100, 1);
    for (std::int64_t i = 0; i < n; i += chunk) {
        const std::int64_t m = std::min(chunk, n - i);
        index.add(m, data + std::size_t(i) * std::size_t(d));
        report.update(i + m);
    }
    report.finish();
}

void FaissIndexBase::adopt(std::unique_ptr<faiss::Index> index) {
    applySearchParams(*index);
    index_ = std::move(index);
}

void FaissIndexBase::searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                                int threads) const {
    OmpThreadsScope scope(threads);
    index_->search(nq, queries, k, sqDist, ids);
}

void FaissIndexBase::writePayload(std::FILE* f, const std::filesystem::path&) const {
    try {
        faiss::write_index(index_.get(), f);
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("faiss write_index failed: ") + e.what());
    }
}

void FaissIndexBase::readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) {
    const long start = std::ftell(f);
    std::unique_ptr<faiss::Index> loaded;
    try {
        loaded.reset(faiss::read_index(f));
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("faiss read_index failed: ") + e.what());
    }
    if (!loaded || loaded->ntotal != n || loaded->d != d)
        throw std::runtime_error("faiss payload does not match its header (n or d)");
    if (std::ftell(f) - start != long(bytes)) throw std::runtime_error("faiss payload has unexpected length");
    checkLoaded(*loaded);
    adopt(std::move(loaded));
}

std::size_t FaissIndexBase::implMemoryBytes() const {
    // Every faiss backend here stores the full vectors; structure overhead is added by subclasses'
    // override where it matters (HNSW links).
    return index_ ? std::size_t(index_->ntotal) * std::size_t(index_->d) * sizeof(float) : 0;
}

void FaissIndexBase::clearImpl() { index_.reset(); }

} // namespace mvr::ann
