#include "ann/NeighborIndex.h"

#include "core/io/TemporaryFiles.h"

#include "ann/IndexFile.h"
#include "ann/ThreadCount.h"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <limits>
#include <memory>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <unistd.h>

namespace mvr::ann {
namespace {

struct FileCloser {
    void operator()(std::FILE* f) const {
        if (f) std::fclose(f);
    }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
    throw std::runtime_error("index file " + path.string() + ": " + why);
}

std::uint64_t position(std::FILE* f, const std::filesystem::path& path) {
    const long p = std::ftell(f);
    if (p < 0) fail(path, "cannot tell position");
    return std::uint64_t(p);
}

void seekTo(std::FILE* f, std::uint64_t pos, const std::filesystem::path& path) {
    if (std::fseek(f, long(pos), SEEK_SET) != 0) fail(path, "cannot seek");
}

} // namespace

NeighborIndex::~NeighborIndex() = default;

std::string NeighborIndex::name() const {
    std::string params = buildParams();
    std::replace(params.begin(), params.end(), ';', ',');
    return std::string(annBackendName(backend())) + "(" + params + ")";
}

namespace {

// A point's value that breaks every backend's ordering (an exact scan's heap rejects all points
// after one NaN, the k-d tree's nth_element is undefined); Volume rejects it, direct callers are
// told here.
void requireFinite(const float* p, std::int64_t i, int d) {
    for (int j = 0; j < d; ++j)
        if (!std::isfinite(p[j]))
            throw std::invalid_argument("NeighborIndex::build: point " + std::to_string(i) + ", value " +
                                        std::to_string(j) + " is not finite");
}

} // namespace

void NeighborIndex::build(const float* data, std::int64_t n, int d, const std::vector<std::int64_t>& labels,
                          const ProgressFn& progress) {
    buildChecked(n, d, data != nullptr, labels, [&](std::int64_t i) { return data + std::size_t(i) * std::size_t(d); },
                 [&] { buildImpl(data, n, d, progress); });
}

void NeighborIndex::buildRows(const float* base, const std::vector<std::int64_t>& rows, int d,
                              const std::vector<std::int64_t>& labels, const ProgressFn& progress) {
    const auto n = std::int64_t(rows.size());
    buildChecked(n, d, base != nullptr, labels, [&](std::int64_t i) { return base + std::size_t(rows[std::size_t(i)]) * std::size_t(d); },
                 [&] { buildRowsImpl(base, rows.data(), n, d, progress); });
}

void NeighborIndex::buildRowsImpl(const float* base, const std::int64_t* rows, std::int64_t n, int d,
                                  const ProgressFn& progress) {
    std::vector<float> gathered(std::size_t(n) * std::size_t(d));
    for (std::int64_t i = 0; i < n; ++i)
        std::copy_n(base + std::size_t(rows[i]) * std::size_t(d), d, gathered.data() + std::size_t(i) * std::size_t(d));
    buildImpl(gathered.data(), n, d, progress);
}

void NeighborIndex::buildChecked(std::int64_t n, int d, bool haveData, const std::vector<std::int64_t>& labels,
                                 const std::function<const float*(std::int64_t)>& point,
                                 const std::function<void()>& buildIt) {
    if (n < 0) throw std::invalid_argument("NeighborIndex::build: negative point count");
    if (d < 1) throw std::invalid_argument("NeighborIndex::build: dimension must be ≥ 1");
    if (n > 0 && !haveData) throw std::invalid_argument("NeighborIndex::build: null data");
    if (!labels.empty() && std::int64_t(labels.size()) != n)
        throw std::invalid_argument("NeighborIndex::build: " + std::to_string(labels.size()) + " labels for " +
                                    std::to_string(n) + " points");
    for (std::int64_t i = 0; i < n; ++i) requireFinite(point(i), i, d);
    std::vector<std::int64_t> newLabels = labels;
    if (newLabels.empty()) {
        newLabels.resize(std::size_t(n));
        std::iota(newLabels.begin(), newLabels.end(), std::int64_t(0));
    }
    built_ = false;
    if (n == 0) {
        clearImpl();
    } else {
        // Labels are in place before the build so backends that break ties by label can use them.
        labels_ = std::move(newLabels);
        buildIt();
    }
    if (n == 0) labels_.clear();
    n_ = n;
    d_ = d;
    built_ = true;
}

void NeighborIndex::search(const float* queries, std::int64_t nq, int k, std::int64_t* outLabels, float* outSqDist,
                           int threads) const {
    if (!built_) throw std::logic_error("NeighborIndex::search before build/load");
    if (k < 1) throw std::invalid_argument("NeighborIndex::search: k must be ≥ 1");
    if (nq < 0) throw std::invalid_argument("NeighborIndex::search: negative query count");
    if (nq == 0) return;
    if (!queries || !outLabels || !outSqDist) throw std::invalid_argument("NeighborIndex::search: null buffer");

    constexpr float kInf = std::numeric_limits<float>::infinity();
    const std::size_t total = std::size_t(nq) * std::size_t(k);
    const int kEff = int(std::min<std::int64_t>(k, n_));
    if (kEff == 0) {
        std::fill(outLabels, outLabels + total, std::int64_t(-1));
        std::fill(outSqDist, outSqDist + total, kInf);
        return;
    }
    // Backends answer at most n results per query; when k > n search for n and pad.
    std::vector<std::int64_t> tmpIds;
    std::vector<float> tmpDist;
    std::int64_t* ids = outLabels;
    float* dist = outSqDist;
    if (kEff != k) {
        tmpIds.resize(std::size_t(nq) * std::size_t(kEff));
        tmpDist.resize(tmpIds.size());
        ids = tmpIds.data();
        dist = tmpDist.data();
    }
    searchImpl(queries, nq, kEff, ids, dist, threads);

    // Map internal ids to labels and normalise every row: invalid ids become (−1, +inf), tiny
    // negative distances from BLAS-based backends are clamped, and rows are re-sorted by
    // (distance, label) so all backends share one order and exact ties are deterministic.
    const std::int64_t n = n_;
    const int t = int(std::min<std::int64_t>(resolveThreads(threads), std::max<std::int64_t>(nq / 4096, 1)));
#pragma omp parallel num_threads(t)
    {
        std::vector<std::pair<float, std::int64_t>> r(static_cast<std::size_t>(kEff));
#pragma omp for schedule(static)
        for (std::int64_t q = 0; q < nq; ++q) {
            for (int j = 0; j < kEff; ++j) {
                const std::int64_t id = ids[std::size_t(q) * kEff + j];
                const float dd = dist[std::size_t(q) * kEff + j];
                if (id < 0 || id >= n || !(dd == dd))
                    r[std::size_t(j)] = {kInf, -1};
                else
                    r[std::size_t(j)] = {std::max(dd, 0.0f), labels_[std::size_t(id)]};
            }
            std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) {
                if (a.first != b.first) return a.first < b.first;
                // Missing entries (label −1, +inf) after real ones even if a real distance were +inf.
                if ((a.second < 0) != (b.second < 0)) return b.second < 0;
                return a.second < b.second;
            });
            // When kEff == k the temporaries are the output itself: row q was read completely above.
            for (int j = 0; j < k; ++j) {
                const std::size_t o = std::size_t(q) * std::size_t(k) + std::size_t(j);
                if (j < kEff) {
                    outLabels[o] = r[std::size_t(j)].second;
                    outSqDist[o] = r[std::size_t(j)].second < 0 ? kInf : r[std::size_t(j)].first;
                } else {
                    outLabels[o] = -1;
                    outSqDist[o] = kInf;
                }
            }
        }
    }
}

void NeighborIndex::save(const std::filesystem::path& path, std::uint64_t key) const {
    if (!built_) throw std::logic_error("NeighborIndex::save before build/load");
    const std::filesystem::path tmp = IndexFile::temporarySibling(path);
    try {
        FilePtr f(std::fopen(tmp.c_str(), "w+b"));
        if (!f) fail(path, "cannot create " + tmp.string() + ": " + std::strerror(errno));
        const io::TemporaryFileGuard guard(tmp); // a SIGINT/SIGTERM removes it; its lock says "alive"
        IndexFileHeader h;
        h.backend = backend();
        h.d = d_;
        h.n = n_;
        h.key = key;
        h.params = buildParams();
        IndexFile::writeHeader(f.get(), h, path); // placeholder; rewritten once sizes and hash are known
        const std::uint64_t payloadStart = position(f.get(), path);
        IndexFile::writeAll(f.get(), labels_.data(), labels_.size() * sizeof(std::int64_t), path);
        if (n_ > 0) {
            std::filesystem::path scratch = path.parent_path();
            if (scratch.empty()) scratch = ".";
            writePayload(f.get(), scratch);
        }
        if (std::fflush(f.get()) != 0 || std::ferror(f.get())) fail(path, "write failed (disk full?)");
        const std::uint64_t payloadEnd = position(f.get(), path);
        h.payloadBytes = payloadEnd - payloadStart;
        seekTo(f.get(), payloadStart, path);
        h.payloadHash = IndexFile::hashRange(f.get(), h.payloadBytes, path);
        seekTo(f.get(), 0, path);
        IndexFile::writeHeader(f.get(), h, path);
        if (std::fflush(f.get()) != 0 || std::ferror(f.get())) fail(path, "write failed (disk full?)");
        // Durable before it becomes visible under the final name: a crash never leaves a torn file.
        if (::fsync(::fileno(f.get())) != 0) fail(path, std::string("fsync failed: ") + std::strerror(errno));
        std::FILE* raw = f.release();
        if (std::fclose(raw) != 0) fail(path, std::string("close failed: ") + std::strerror(errno));
        std::error_code ec;
        std::filesystem::rename(tmp, path, ec);
        if (ec) fail(path, "cannot rename " + tmp.string() + ": " + ec.message());
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw;
    }
}

void NeighborIndex::load(const std::filesystem::path& path) {
    FilePtr f(std::fopen(path.c_str(), "rb"));
    if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
    const IndexFileHeader h = IndexFile::readHeader(f.get(), path);
    if (h.backend != backend())
        fail(path, "holds a " + std::string(annBackendName(h.backend)) + " index, expected " +
                       std::string(annBackendName(backend())));
    if (h.params != buildParams()) fail(path, "built with '" + h.params + "', expected '" + buildParams() + "'");
    const std::uint64_t payloadStart = position(f.get(), path);
    if (std::fseek(f.get(), 0, SEEK_END) != 0) fail(path, "cannot seek");
    const std::uint64_t fileSize = position(f.get(), path);
    if (fileSize != payloadStart + h.payloadBytes)
        fail(path, (fileSize < payloadStart + h.payloadBytes ? "truncated: " : "trailing bytes: ") +
                       std::to_string(fileSize) + " bytes, header says " + std::to_string(payloadStart + h.payloadBytes));
    seekTo(f.get(), payloadStart, path);
    if (IndexFile::hashRange(f.get(), h.payloadBytes, path) != h.payloadHash) fail(path, "corrupt payload (hash mismatch)");
    seekTo(f.get(), payloadStart, path);

    std::vector<std::int64_t> labels(std::size_t(h.n));
    IndexFile::readAll(f.get(), labels.data(), labels.size() * sizeof(std::int64_t), path);
    const std::uint64_t rest = h.payloadBytes - std::uint64_t(h.n) * sizeof(std::int64_t);
    if (h.n > 0) {
        readPayload(f.get(), rest, h.n, h.d);
    } else {
        if (rest != 0) fail(path, "payload for an empty index");
        clearImpl();
    }
    labels_ = std::move(labels);
    n_ = h.n;
    d_ = h.d;
    built_ = true;
}

std::size_t NeighborIndex::memoryBytes() const {
    return sizeof(*this) + labels_.capacity() * sizeof(std::int64_t) + (n_ > 0 ? implMemoryBytes() : 0);
}

} // namespace mvr::ann
