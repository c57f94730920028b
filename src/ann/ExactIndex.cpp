#include "ann/ExactIndex.h"

#include "ann/IndexFile.h"
#include "ann/ThreadCount.h"

#include <algorithm>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace mvr::ann {
namespace {

constexpr std::int64_t kQueryBlock = 8;
constexpr std::int64_t kPointBlock = 1024;

struct Candidate {
    float dist;
    std::int64_t label;
    std::int64_t id;
};
// Max-heap order: the worst of the current k on top; "worse" = larger distance, then larger label.
inline bool better(const Candidate& a, const Candidate& b) {
    return a.dist < b.dist || (a.dist == b.dist && a.label < b.label);
}

} // namespace

ExactIndex::~ExactIndex() = default;

void ExactIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    ProgressReporter report(progress, "copy", n);
    std::vector<float> points(std::size_t(n) * std::size_t(d));
    const std::int64_t chunk = std::max<std::int64_t>(n / 100, 1);
    for (std::int64_t i = 0; i < n; i += chunk) {
        const std::int64_t m = std::min(chunk, n - i);
        std::copy_n(data + std::size_t(i) * std::size_t(d), std::size_t(m) * std::size_t(d),
                    points.data() + std::size_t(i) * std::size_t(d));
        report.update(i + m);
    }
    report.finish();
    points_ = std::move(points);
}

void ExactIndex::searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                            int threads) const {
    const std::int64_t n = size();
    const int d = dims();
    const std::int64_t blocks = (nq + kQueryBlock - 1) / kQueryBlock;
    const int t = int(std::min<std::int64_t>(resolveThreads(threads), blocks));
    std::exception_ptr error;
    std::mutex errorMutex;
#pragma omp parallel num_threads(t)
    {
        std::vector<Candidate> heaps(std::size_t(kQueryBlock) * std::size_t(k));
        std::size_t counts[kQueryBlock];
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t b = 0; b < blocks; ++b) {
            try {
                const std::int64_t q0 = b * kQueryBlock, q1 = std::min(nq, q0 + kQueryBlock);
                std::fill(counts, counts + kQueryBlock, std::size_t(0));
                for (std::int64_t p0 = 0; p0 < n; p0 += kPointBlock) {
                    const std::int64_t p1 = std::min(n, p0 + kPointBlock);
                    for (std::int64_t q = q0; q < q1; ++q) {
                        const float* qv = queries + std::size_t(q) * std::size_t(d);
                        Candidate* heap = heaps.data() + std::size_t(q - q0) * std::size_t(k);
                        std::size_t& count = counts[q - q0];
                        for (std::int64_t p = p0; p < p1; ++p) {
                            const float dist = squaredDistance(qv, points_.data() + std::size_t(p) * std::size_t(d), d);
                            if (count == std::size_t(k) && !(dist <= heap[0].dist)) continue; // cheap reject
                            const Candidate c{dist, labelOf(p), p};
                            if (count < std::size_t(k)) {
                                heap[count++] = c;
                                std::push_heap(heap, heap + count, better);
                            } else if (better(c, heap[0])) {
                                std::pop_heap(heap, heap + count, better);
                                heap[count - 1] = c;
                                std::push_heap(heap, heap + count, better);
                            }
                        }
                    }
                }
                for (std::int64_t q = q0; q < q1; ++q) {
                    Candidate* heap = heaps.data() + std::size_t(q - q0) * std::size_t(k);
                    const std::size_t count = counts[q - q0];
                    std::sort_heap(heap, heap + count, better);
                    for (std::size_t j = 0; j < std::size_t(k); ++j) {
                        const std::size_t o = std::size_t(q) * std::size_t(k) + j;
                        ids[o] = j < count ? heap[j].id : -1;
                        sqDist[o] = j < count ? heap[j].dist : std::numeric_limits<float>::infinity();
                    }
                }
            } catch (...) {
                std::lock_guard lock(errorMutex);
                if (!error) error = std::current_exception();
            }
        }
    }
    if (error) std::rethrow_exception(error);
}

void ExactIndex::writePayload(std::FILE* f, const std::filesystem::path&) const {
    IndexFile::writeAll(f, points_.data(), points_.size() * sizeof(float), "<exact payload>");
}

void ExactIndex::readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) {
    if (bytes != std::uint64_t(n) * std::uint64_t(d) * sizeof(float)) throw std::runtime_error("exact payload has wrong size");
    std::vector<float> points(std::size_t(n) * std::size_t(d));
    IndexFile::readAll(f, points.data(), bytes, "<exact payload>");
    points_ = std::move(points);
}

} // namespace mvr::ann
