#pragma once
// Seeded synthetic data for the ann tests: clustered Gaussians (like tissue classes in a
// multiplexed volume) and queries interpolated between nearby points plus noise (like trilinear
// ray samples, which fall between voxels and sometimes between clusters).
#include "ann/ExactIndex.h"
#include "core/Random.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <string>
#include <system_error>
#include <unistd.h>
#include <utility>
#include <vector>

namespace mvr::ann::test {

inline std::vector<float> clusteredPoints(std::int64_t n, int d, int clusters, std::uint64_t seed, double spread = 0.15) {
    Random rng(seed);
    std::vector<float> centres(std::size_t(clusters) * std::size_t(d));
    for (auto& c : centres) c = float(rng.uniform(-1.0, 1.0));
    std::vector<float> x(std::size_t(n) * std::size_t(d));
    for (std::int64_t i = 0; i < n; ++i) {
        const auto c = std::size_t(rng.next() % std::uint64_t(clusters));
        for (int j = 0; j < d; ++j)
            x[std::size_t(i) * d + j] = centres[c * d + j] + float(spread * rng.normal());
    }
    return x;
}

// Each query: a random point mixed with a random other point (30 % of the time any point, which
// crosses clusters; else the next one in the list) plus a little noise.
inline std::vector<float> interpolatedQueries(const std::vector<float>& x, int d, std::int64_t nq, std::uint64_t seed) {
    Random rng(seed);
    const std::int64_t n = std::int64_t(x.size()) / d;
    std::vector<float> q(std::size_t(nq) * std::size_t(d));
    for (std::int64_t i = 0; i < nq; ++i) {
        const auto a = std::int64_t(rng.next() % std::uint64_t(n));
        const auto b = rng.uniform() < 0.3 ? std::int64_t(rng.next() % std::uint64_t(n)) : (a + 1) % n;
        const double t = rng.uniform();
        for (int j = 0; j < d; ++j)
            q[std::size_t(i) * d + j] = float((1 - t) * x[std::size_t(a) * d + j] + t * x[std::size_t(b) * d + j] +
                                              0.01 * rng.normal());
    }
    return q;
}

struct Knn {
    std::vector<std::int64_t> labels;
    std::vector<float> dist;
};

// The plain O(N·Q) definition: every distance, sorted by (distance, label).
inline Knn naiveKnn(const std::vector<float>& x, const std::vector<std::int64_t>& labels, int d,
                    const std::vector<float>& q, int k) {
    const std::int64_t n = std::int64_t(x.size()) / d, nq = std::int64_t(q.size()) / d;
    Knn r{std::vector<std::int64_t>(std::size_t(nq) * k, -1), std::vector<float>(std::size_t(nq) * k)};
    std::vector<std::pair<float, std::int64_t>> all(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < nq; ++i) {
        for (std::int64_t p = 0; p < n; ++p)
            all[std::size_t(p)] = {ExactIndex::squaredDistance(&q[std::size_t(i) * d], &x[std::size_t(p) * d], d),
                                   labels[std::size_t(p)]};
        std::sort(all.begin(), all.end());
        for (int j = 0; j < k && j < n; ++j) {
            r.labels[std::size_t(i) * k + j] = all[std::size_t(j)].second;
            r.dist[std::size_t(i) * k + j] = all[std::size_t(j)].first;
        }
    }
    return r;
}

inline Knn search(const NeighborIndex& index, const std::vector<float>& q, int k, int threads = 0) {
    const std::int64_t nq = std::int64_t(q.size()) / index.dims();
    Knn r{std::vector<std::int64_t>(std::size_t(nq) * k), std::vector<float>(std::size_t(nq) * k)};
    index.search(q.data(), nq, k, r.labels.data(), r.dist.data(), threads);
    return r;
}

// Fraction of the true k nearest labels found among the first k results.
inline double recall(const Knn& truth, const Knn& got, int k) {
    const std::size_t nq = truth.labels.size() / std::size_t(k);
    std::size_t hits = 0;
    for (std::size_t i = 0; i < nq; ++i)
        for (int a = 0; a < k; ++a)
            for (int b = 0; b < k; ++b)
                if (truth.labels[i * k + a] == got.labels[i * k + b] && truth.labels[i * k + a] >= 0) {
                    ++hits;
                    break;
                }
    return double(hits) / double(nq * std::size_t(k));
}

// Recall@1 over rows of a k-wide result.
inline double recallAt1(const Knn& truth, const Knn& got, int k) {
    const std::size_t nq = truth.labels.size() / std::size_t(k);
    std::size_t hits = 0;
    for (std::size_t i = 0; i < nq; ++i) hits += truth.labels[i * k] == got.labels[i * k];
    return double(hits) / double(nq);
}

// A fresh folder under the system temp dir, removed with everything in it at scope end.
class TempDir {
public:
    TempDir() {
        static int counter = 0;
        path_ = std::filesystem::temp_directory_path() /
                ("mvr-ann-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
                 std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace mvr::ann::test
