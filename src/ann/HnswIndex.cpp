#include "ann/HnswIndex.h"

#include "ann/HnswIndexRelink.h"
#include "ann/HnswSearch.h"
#include "ann/IndexFile.h"
#include "ann/ThreadCount.h"

#include <omp.h>
#include <sys/stat.h>

#include <atomic>
#include <functional>
#include <cerrno>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <system_error>

namespace mvr::ann {

using Hnsw = hnswlib::HierarchicalNSW<float>;

struct HnswIndex::Impl {
    // Declared before `alg`: the graph keeps a pointer into the space, so it must die first.
    std::unique_ptr<hnswlib::L2Space> space;
    std::unique_ptr<Hnsw> alg;
    // Search scratch (one per concurrently searching thread), reused across calls; dropped with
    // the graph.
    std::mutex poolMutex;
    std::vector<std::unique_ptr<HnswSearch>> pool;

    void adopt(std::unique_ptr<Hnsw> a, std::unique_ptr<hnswlib::L2Space> s) {
        reset();
        alg = std::move(a);
        space = std::move(s);
    }

    std::unique_ptr<HnswSearch> takeSearcher() {
        std::lock_guard lock(poolMutex);
        if (pool.empty()) return std::make_unique<HnswSearch>(*alg);
        auto s = std::move(pool.back());
        pool.pop_back();
        return s;
    }
    void giveBack(std::unique_ptr<HnswSearch> s) {
        std::lock_guard lock(poolMutex);
        pool.push_back(std::move(s));
    }
    void reset() {
        std::lock_guard lock(poolMutex);
        pool.clear();
    }
};

namespace {

// hnswlib writes through its own std::ofstream and never reports a failed write. We recompute
// the size its saveIndex must produce and compare it with the file it left behind.
std::uint64_t expectedSaveSize(const Hnsw& a) {
    std::uint64_t s = sizeof(a.offsetLevel0_) + sizeof(a.max_elements_) + sizeof(a.cur_element_count) +
                      sizeof(a.size_data_per_element_) + sizeof(a.label_offset_) + sizeof(a.offsetData_) +
                      sizeof(a.maxlevel_) + sizeof(a.enterpoint_node_) + sizeof(a.maxM_) + sizeof(a.maxM0_) +
                      sizeof(a.M_) + sizeof(a.mult_) + sizeof(a.ef_construction_);
    s += std::uint64_t(a.cur_element_count) * a.size_data_per_element_;
    for (std::size_t i = 0; i < a.cur_element_count; ++i)
        s += sizeof(unsigned int) + (a.element_levels_[i] > 0 ? a.size_links_per_element_ * a.element_levels_[i] : 0);
    return s;
}

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f) std::fclose(f);
    }
};

} // namespace

HnswIndex::HnswIndex(int M, int efConstruction, int ef, int buildThreads)
    : impl_(std::make_unique<Impl>()), M_(M), efConstruction_(efConstruction), ef_(ef), buildThreads_(buildThreads) {
    if (M < 2) throw std::invalid_argument("HnswIndex: M must be ≥ 2");
    if (efConstruction < 1) throw std::invalid_argument("HnswIndex: efConstruction must be ≥ 1");
    if (ef < 1) throw std::invalid_argument("HnswIndex: ef must be ≥ 1");
}

HnswIndex::~HnswIndex() = default;

int HnswIndex::effectiveBuildThreads() const { return buildThreads_ == 0 ? 1 : resolveThreads(buildThreads_); }

std::string HnswIndex::buildParams() const {
    // A threaded graph differs from build to build: its key says so, so that it never stands for
    // the reproducible serial build (whose key has no such part). Re-linked graphs are keyed apart.
    return "M=" + std::to_string(M_) + ";efC=" + std::to_string(efConstruction_) + ";seed=" + std::to_string(kSeed) +
           (effectiveBuildThreads() > 1 ? ";build=threaded" : "") + (relink_ ? ";relink" : "");
}

SearchParams HnswIndex::searchParams() const {
    SearchParams p;
    p.ef = ef_;
    p.librarySearch = librarySearch_;
    return p;
}

void HnswIndex::setEf(int ef) {
    if (ef < 1) throw std::invalid_argument("HnswIndex: ef must be ≥ 1");
    ef_ = ef;
    if (impl_->alg) impl_->alg->setEf(std::size_t(ef));
}

void HnswIndex::clearImpl() {
    impl_->reset();
    impl_->alg.reset();
    impl_->space.reset();
}

void HnswIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    addPoints(n, d, progress, [&](std::int64_t i) { return data + std::size_t(i) * std::size_t(d); });
}

void HnswIndex::buildRowsImpl(const float* base, const std::int64_t* rows, std::int64_t n, int d,
                              const ProgressFn& progress) {
    addPoints(n, d, progress, [&](std::int64_t i) { return base + std::size_t(rows[i]) * std::size_t(d); });
}

void HnswIndex::addPoints(std::int64_t n, int d, const ProgressFn& progress,
                          const std::function<const float*(std::int64_t)>& point) {
    auto space = std::make_unique<hnswlib::L2Space>(std::size_t(d));
    auto alg = std::make_unique<Hnsw>(space.get(), std::size_t(n), std::size_t(M_), std::size_t(efConstruction_), kSeed);
    ProgressReporter report(progress, "add", n);
    // Internal label = position; NeighborIndex maps positions to the caller's labels.
    alg->addPoint(point(0), 0);
    const int threads = int(std::min<std::int64_t>(effectiveBuildThreads(), std::max<std::int64_t>(n / 64, 1)));
    if (threads <= 1) {
        for (std::int64_t i = 1; i < n; ++i) {
            alg->addPoint(point(i), std::size_t(i));
            report.update(i + 1);
        }
    } else {
        std::atomic<std::int64_t> done{1};
        std::atomic<bool> failed{false};
        std::exception_ptr error;
        std::mutex errorMutex;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
        for (std::int64_t i = 1; i < n; ++i) {
            if (failed.load(std::memory_order_relaxed)) continue; // an error or a Cancelled: stop adding
            try {
                alg->addPoint(point(i), std::size_t(i));
                const std::int64_t c = done.fetch_add(1, std::memory_order_relaxed) + 1;
                // One thread talks to the callback, so a ProgressFn need not be thread-safe (it may
                // throw ann::Cancelled: caught here, never let out of the OpenMP region).
                if (omp_get_thread_num() == 0) report.update(c);
            } catch (...) {
                std::lock_guard lock(errorMutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
        }
        if (error) std::rethrow_exception(error);
    }
    report.finish();
    relinked_ = relink_ ? ann::relinkUnreachable(*alg).linksAdded : 0;
    alg->setEf(std::size_t(ef_));
    impl_->adopt(std::move(alg), std::move(space));
}

void HnswIndex::searchLibrary(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                              int threads) const {
    const Hnsw& alg = *impl_->alg;
    const int d = dims();
    const int t = int(std::min<std::int64_t>(resolveThreads(threads), std::max<std::int64_t>(nq / 16, 1)));
    std::exception_ptr error;
    std::mutex errorMutex;
    // searchKnn is const and safe to run concurrently once the graph is complete (each call takes
    // its own visited list from hnswlib's locked pool).
#pragma omp parallel for num_threads(t) schedule(dynamic, 32)
    for (std::int64_t q = 0; q < nq; ++q) {
        std::int64_t* outIds = ids + std::size_t(q) * std::size_t(k);
        float* outDist = sqDist + std::size_t(q) * std::size_t(k);
        try {
            auto result = alg.searchKnn(queries + std::size_t(q) * std::size_t(d), std::size_t(k));
            int m = int(result.size()); // the queue pops the farthest first
            for (int j = m; j < k; ++j) {
                outIds[j] = -1;
                outDist[j] = std::numeric_limits<float>::infinity();
            }
            while (!result.empty()) {
                --m;
                outIds[m] = std::int64_t(result.top().second);
                outDist[m] = result.top().first;
                result.pop();
            }
        } catch (...) {
            std::lock_guard lock(errorMutex);
            if (!error) error = std::current_exception();
        }
    }
    if (error) std::rethrow_exception(error);
}

void HnswIndex::searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                           int threads) const {
    if (librarySearch_) {
        searchLibrary(queries, nq, k, ids, sqDist, threads);
        return;
    }
    const int d = dims();
    const int t = int(std::min<std::int64_t>(resolveThreads(threads), std::max<std::int64_t>(nq / 16, 1)));
    std::exception_ptr error;
    std::mutex errorMutex;
    Impl& impl = *impl_;
#pragma omp parallel num_threads(t)
    {
        std::unique_ptr<HnswSearch> searcher;
        try {
            searcher = impl.takeSearcher();
        } catch (...) {
            std::lock_guard lock(errorMutex);
            if (!error) error = std::current_exception();
        }
#pragma omp for schedule(dynamic, 32)
        for (std::int64_t q = 0; q < nq; ++q) {
            if (!searcher) continue;
            std::int64_t* outIds = ids + std::size_t(q) * std::size_t(k);
            float* outDist = sqDist + std::size_t(q) * std::size_t(k);
            const int m = searcher->search(queries + std::size_t(q) * std::size_t(d), k, ef_, outIds, outDist);
            for (int j = m; j < k; ++j) {
                outIds[j] = -1;
                outDist[j] = std::numeric_limits<float>::infinity();
            }
        }
        if (searcher) impl.giveBack(std::move(searcher));
    }
    if (error) std::rethrow_exception(error);
}

void HnswIndex::writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const {
    const Hnsw& alg = *impl_->alg;
    // hnswlib only saves to a named file: an unnamed one (IndexFile::Scratch), so a crash leaves no copy.
    const IndexFile::Scratch tmp(scratchDir);
    // saveIndex is not const in hnswlib 0.6.2 although it only reads.
    const_cast<Hnsw&>(alg).saveIndex(tmp.path());
    const std::uint64_t expected = expectedSaveSize(alg);
    struct stat st{};
    if (::fstat(tmp.fd(), &st) != 0 || std::uint64_t(st.st_size) != expected)
        throw std::runtime_error("hnswlib saveIndex to a scratch file in " + scratchDir.string() + " failed: wrote " +
                                 std::to_string(std::uint64_t(st.st_size)) + " bytes, expected " + std::to_string(expected));
    std::unique_ptr<std::FILE, FileCloser> in(std::fopen(tmp.path().c_str(), "rb"));
    if (!in) throw std::runtime_error("cannot reopen the scratch file: " + std::string(std::strerror(errno)));
    IndexFile::copyRange(in.get(), f, expected, scratchDir / "(scratch)");
}

void HnswIndex::readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) {
    // hnswlib only loads from a named file: copy the (already verified) payload into an unnamed
    // scratch file (IndexFile::Scratch: the temp folder, else memory), which nobody else can open.
    std::error_code tec;
    std::filesystem::path scratchDir = std::filesystem::temp_directory_path(tec);
    if (tec) scratchDir = "/nonexistent"; // memfd
    const IndexFile::Scratch tmp(scratchDir);
    {
        std::unique_ptr<std::FILE, FileCloser> out(std::fopen(tmp.path().c_str(), "wb"));
        if (!out) throw std::runtime_error("cannot open the scratch file: " + std::string(std::strerror(errno)));
        IndexFile::copyRange(f, out.get(), bytes, scratchDir / "(scratch)");
        std::FILE* raw = out.release();
        if (std::fclose(raw) != 0) throw std::runtime_error("cannot write the scratch file (disk full?)");
    }
    auto space = std::make_unique<hnswlib::L2Space>(std::size_t(d));
    // The space-only constructor leaves every member uninitialised; give the ones loadIndex reads
    // before writing (num_deleted_ is only ever incremented there) defined values.
    auto alg = std::make_unique<Hnsw>(space.get());
    alg->num_deleted_ = 0;
    alg->cur_element_count = 0;
    alg->data_level0_memory_ = nullptr;
    alg->linkLists_ = nullptr;
    alg->visited_list_pool_ = nullptr;
    try {
        alg->loadIndex(tmp.path(), space.get());
    } catch (...) {
        // A half-loaded graph cannot be destroyed safely (its destructor walks arrays that may be
        // partly allocated); leaking it is the lesser evil. Unreachable for verified payloads
        // except on out-of-memory.
        (void)alg.release();
        throw;
    }
    if (std::int64_t(alg->cur_element_count) != n || alg->data_size_ != std::size_t(d) * sizeof(float) ||
        alg->M_ != std::size_t(M_))
        throw std::runtime_error("hnsw payload does not match its header (n, d or M)");
    relinked_ = 0;
    alg->setEf(std::size_t(ef_));
    impl_->adopt(std::move(alg), std::move(space));
}

std::size_t HnswIndex::implMemoryBytes() const {
    const Hnsw* a = impl_->alg.get();
    if (!a) return 0;
    std::size_t upper = 0;
    for (std::size_t i = 0; i < a->cur_element_count; ++i)
        if (a->element_levels_[i] > 0) upper += a->size_links_per_element_ * std::size_t(a->element_levels_[i]);
    const std::size_t n = a->max_elements_;
    return n * a->size_data_per_element_                // level-0 links + vector + label
           + upper                                      // upper-level links
           + n * (sizeof(char*) + sizeof(int) + sizeof(std::mutex)) // linkLists_, element_levels_, locks
           + a->label_lookup_.size() * 32 + a->label_lookup_.bucket_count() * sizeof(void*) +
           Hnsw::max_update_element_locks * sizeof(std::mutex) +
           std::size_t(resolveThreads(0)) * n * sizeof(std::uint32_t); // search scratch per thread
}

std::int64_t HnswIndex::unreachableFromEntry() const {
    if (!impl_ || !impl_->alg) return 0;
    const Hnsw& a = *impl_->alg;
    const std::size_t n = a.cur_element_count;
    if (n == 0) return 0;
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<hnswlib::tableint> queue{a.enterpoint_node_};
    seen[a.enterpoint_node_] = 1;
    for (std::size_t h = 0; h < queue.size(); ++h) {
        // hnswlib's accessors are not const-correct; nothing is written.
        auto* list = const_cast<Hnsw&>(a).get_linklist0(queue[h]);
        const std::size_t cnt = const_cast<Hnsw&>(a).getListCount(list);
        const auto* links = reinterpret_cast<const hnswlib::tableint*>(list + 1);
        for (std::size_t j = 0; j < cnt; ++j)
            if (!seen[links[j]]) {
                seen[links[j]] = 1;
                queue.push_back(links[j]);
            }
    }
    return std::int64_t(n - queue.size());
}

} // namespace mvr::ann
