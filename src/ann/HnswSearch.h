#pragma once
// k-NN search over a built hnswlib 0.6.2 graph without the library's per-query costs: hnswlib's
// searchKnn increments two shared std::atomic counters on every hop (metrics), locks a mutex to
// borrow a visited list and allocates its priority queues per query — with several threads the
// atomics alone bounce one cache line between cores. This is the same algorithm (greedy descent
// through the upper layers, then the ef-bounded best-first search of layer 0, no deletions) on
// per-thread scratch buffers, so it returns exactly what searchKnn returns (tested). (Starting
// layer 0 at the node of the sample's nearest corner voxel instead of descending was measured on
// the 128³ phantom: 2.2× slower searches — the beam must first climb out of that voxel's dense
// cluster — and removed.)
// Header-only and internal to mvr::ann: include it only from HnswIndex.cpp — hnswlib 0.6.2 defines
// non-inline functions in its headers, so one translation unit per binary may include them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <hnswlib/hnswlib.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace mvr::ann {

class HnswSearch {
public:
    using Graph = hnswlib::HierarchicalNSW<float>;
    using Node = hnswlib::tableint;

    explicit HnswSearch(const Graph& g);

    // The k nearest of `query` (ascending squared distance) into outIds (hnswlib labels) and
    // outSqDist; fewer than k found → the rest are left untouched and the count is returned.
    int search(const float* query, int k, int ef, std::int64_t* outIds, float* outSqDist);

private:
    using Pair = std::pair<float, Node>;
    float distance(const float* q, Node n) const;
    Node descend(const float* q) const;

    const Graph& g_;
    std::vector<std::uint32_t> visited_;
    std::uint32_t tag_ = 0;
    std::vector<Pair> top_, cand_;
};

namespace hnsw_search_detail {

// Max-heap on distance (top = farthest) and min-heap (top = nearest), both with std::*_heap.
struct Farther {
    bool operator()(const std::pair<float, HnswSearch::Node>& a, const std::pair<float, HnswSearch::Node>& b) const {
        return a.first < b.first;
    }
};
struct Nearer {
    bool operator()(const std::pair<float, HnswSearch::Node>& a, const std::pair<float, HnswSearch::Node>& b) const {
        return a.first > b.first;
    }
};

} // namespace hnsw_search_detail

inline HnswSearch::HnswSearch(const Graph& g) : g_(g), visited_(g.cur_element_count, 0) {}

inline float HnswSearch::distance(const float* q, Node n) const {
    return g_.fstdistfunc_(q, g_.getDataByInternalId(n), g_.dist_func_param_);
}

inline HnswSearch::Node HnswSearch::descend(const float* q) const {
    Node cur = g_.enterpoint_node_;
    float curDist = distance(q, cur);
    for (int level = g_.maxlevel_; level > 0; --level) {
        bool changed = true;
        while (changed) {
            changed = false;
            unsigned int* data = g_.get_linklist(cur, level);
            const int size = g_.getListCount(data);
            const Node* links = reinterpret_cast<const Node*>(data + 1);
            for (int i = 0; i < size; ++i) {
                const float d = distance(q, links[i]);
                if (d < curDist) {
                    curDist = d;
                    cur = links[i];
                    changed = true;
                }
            }
        }
    }
    return cur;
}

inline int HnswSearch::search(const float* query, int k, int ef, std::int64_t* outIds, float* outSqDist) {
    if (g_.cur_element_count == 0) return 0;
    if (++tag_ == 0) { // wrapped: clear the marks once every 2³² queries
        std::fill(visited_.begin(), visited_.end(), 0u);
        tag_ = 1;
    }
    const std::size_t efEff = std::size_t(std::max(ef, k));
    const Node ep = descend(query);

    top_.clear();
    cand_.clear();
    float lowerBound = distance(query, ep);
    top_.emplace_back(lowerBound, ep);
    cand_.emplace_back(lowerBound, ep);
    visited_[ep] = tag_;
    while (!cand_.empty()) {
        const Pair current = cand_.front();
        if (current.first > lowerBound) break;
        std::pop_heap(cand_.begin(), cand_.end(), hnsw_search_detail::Nearer{});
        cand_.pop_back();
        unsigned int* data = g_.get_linklist0(current.second);
        const int size = g_.getListCount(data);
        const Node* links = reinterpret_cast<const Node*>(data + 1);
        for (int j = 0; j < size; ++j) {
            const Node c = links[j];
            if (visited_[c] == tag_) continue;
            visited_[c] = tag_;
            const float d = distance(query, c);
            if (top_.size() < efEff || lowerBound > d) {
                cand_.emplace_back(d, c);
                std::push_heap(cand_.begin(), cand_.end(), hnsw_search_detail::Nearer{});
                top_.emplace_back(d, c);
                std::push_heap(top_.begin(), top_.end(), hnsw_search_detail::Farther{});
                if (top_.size() > efEff) {
                    std::pop_heap(top_.begin(), top_.end(), hnsw_search_detail::Farther{});
                    top_.pop_back();
                }
                lowerBound = top_.front().first;
            }
        }
    }
    std::sort_heap(top_.begin(), top_.end(), hnsw_search_detail::Farther{}); // ascending distance
    const int m = std::min<int>(k, int(top_.size()));
    for (int j = 0; j < m; ++j) {
        outIds[j] = std::int64_t(g_.getExternalLabel(top_[std::size_t(j)].second));
        outSqDist[j] = top_[std::size_t(j)].first;
    }
    return m;
}

} // namespace mvr::ann
