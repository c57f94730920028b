#include "bench/ExactKnn.h"

#include "core/Random.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace mvr::bench {

namespace {

float sqDist(const float* a, const float* b, int d) {
    float s = 0.f;
    for (int j = 0; j < d; ++j) {
        const float t = a[j] - b[j];
        s += t * t;
    }
    return s;
}

// Runs f(i) for i in [0, n) on `threads` threads (static blocks).
template <class F> void parallelFor(std::int64_t n, int threads, F f) {
    const int t = std::max(1, threads);
    std::vector<std::thread> pool;
    for (int w = 0; w < t; ++w)
        pool.emplace_back([=, &f] {
            for (std::int64_t i = w; i < n; i += t) f(i);
        });
    for (auto& th : pool) th.join();
}

} // namespace

ExactKnn::ExactKnn(const float* points, std::int64_t n, int d, std::vector<std::int64_t> labels, int threads)
    : d_(d), threads_(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()))) {
    if (d <= kKdTreeMaxDims) {
        tree_ = std::make_unique<ann::KdTreeIndex>();
        tree_->build(points, n, d, labels);
        return;
    }
    const std::int64_t c = std::max<std::int64_t>(1, std::min<std::int64_t>(n, std::int64_t(2.0 * std::sqrt(double(n)))));
    // Seeded pivots: a partial Fisher–Yates over the point indices.
    std::vector<std::int64_t> idx(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) idx[std::size_t(i)] = i;
    Random rng(12345);
    for (std::int64_t i = 0; i < c; ++i)
        std::swap(idx[std::size_t(i)], idx[std::size_t(i + std::int64_t(rng.next() % std::uint64_t(n - i)))]);
    pivots_.assign(idx.begin(), idx.begin() + c);
    pivotData_.resize(std::size_t(c) * std::size_t(d));
    for (std::int64_t g = 0; g < c; ++g)
        std::copy_n(points + pivots_[std::size_t(g)] * d, d, pivotData_.data() + g * d);
    std::vector<std::int32_t> group(static_cast<std::size_t>(n));
    std::vector<float> gdist(static_cast<std::size_t>(n));
    parallelFor(n, threads_, [&](std::int64_t i) {
        float best = std::numeric_limits<float>::infinity();
        std::int32_t bg = 0;
        for (std::int64_t g = 0; g < c; ++g) {
            const float s = sqDist(points + i * d, pivotData_.data() + g * d, d);
            if (s < best) best = s, bg = std::int32_t(g);
        }
        group[std::size_t(i)] = bg;
        gdist[std::size_t(i)] = best;
    });
    start_.assign(std::size_t(c) + 1, 0);
    for (std::int64_t i = 0; i < n; ++i) ++start_[std::size_t(group[std::size_t(i)]) + 1];
    for (std::int64_t g = 0; g < c; ++g) start_[std::size_t(g + 1)] += start_[std::size_t(g)];
    std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
    points_.resize(std::size_t(n) * std::size_t(d));
    labels_.resize(static_cast<std::size_t>(n));
    radius_.assign(std::size_t(c), 0.0);
    for (std::int64_t i = 0; i < n; ++i) {
        const std::int32_t g = group[std::size_t(i)];
        const std::int64_t at = fill[std::size_t(g)]++;
        std::copy_n(points + i * d, d, points_.data() + at * d);
        labels_[std::size_t(at)] = labels.empty() ? i : labels[std::size_t(i)];
        radius_[std::size_t(g)] = std::max(radius_[std::size_t(g)], std::sqrt(double(gdist[std::size_t(i)])));
    }
}

std::string ExactKnn::method() const {
    if (tree_) return "k-d tree, " + std::to_string(tree_->leafCount()) + " leaves";
    return std::to_string(pivots_.size()) + " pivot groups";
}

void ExactKnn::search(const float* queries, std::int64_t nq, int k, std::int64_t* outLabels,
                            float* outSqDist) const {
    if (tree_) {
        tree_->search(queries, nq, k, outLabels, outSqDist, threads_);
        return;
    }
    const std::int64_t c = std::int64_t(pivots_.size());
    const int d = d_;
    parallelFor(nq, threads_, [&](std::int64_t q) {
        const float* x = queries + q * d;
        std::vector<std::pair<double, std::int64_t>> order(static_cast<std::size_t>(c));
        for (std::int64_t g = 0; g < c; ++g) {
            const double pd = std::sqrt(double(sqDist(x, pivotData_.data() + g * d, d)));
            const double lb = pd - radius_[std::size_t(g)];
            order[std::size_t(g)] = {lb - 1e-5 * (pd + radius_[std::size_t(g)]) - 1e-12, g};
        }
        std::sort(order.begin(), order.end());
        // The k best so far as a max-heap of (distance, label).
        std::vector<std::pair<float, std::int64_t>> heap;
        heap.reserve(std::size_t(k) + 1);
        auto worse = [](const std::pair<float, std::int64_t>& a, const std::pair<float, std::int64_t>& b) {
            return a.first < b.first || (a.first == b.first && a.second < b.second);
        };
        for (const auto& [lb, g] : order) {
            if (std::int64_t(heap.size()) == k && lb > 0.0 && lb * lb > double(heap.front().first)) break;
            for (std::int64_t i = start_[std::size_t(g)]; i < start_[std::size_t(g) + 1]; ++i) {
                const std::pair<float, std::int64_t> cand{sqDist(x, points_.data() + i * d, d), labels_[std::size_t(i)]};
                if (std::int64_t(heap.size()) < k) {
                    heap.push_back(cand);
                    std::push_heap(heap.begin(), heap.end(), worse);
                } else if (worse(cand, heap.front())) {
                    std::pop_heap(heap.begin(), heap.end(), worse);
                    heap.back() = cand;
                    std::push_heap(heap.begin(), heap.end(), worse);
                }
            }
        }
        std::sort_heap(heap.begin(), heap.end(), worse);
        for (int j = 0; j < k; ++j) {
            const std::size_t o = std::size_t(q) * std::size_t(k) + std::size_t(j);
            if (j < int(heap.size())) {
                outLabels[o] = heap[std::size_t(j)].second;
                outSqDist[o] = heap[std::size_t(j)].first;
            } else {
                outLabels[o] = -1;
                outSqDist[o] = std::numeric_limits<float>::infinity();
            }
        }
    });
}

} // namespace mvr::bench
