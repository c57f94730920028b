#pragma once
// Re-linking of hnswlib layer-0 points that no directed path from the entry point reaches
// (HnswIndex::unreachableFromEntry). hnswlib's neighbour heuristic drops most links between tight,
// far-apart clusters, so layer 0 can fall apart into components that only the upper layers join:
// a search whose descent ends in another component never finds them, whatever its ef. Measured on
// tests/unit/ann/HnswIndexTest.cpp's tight clusters (M = 4): see that test.
// Header-only and included by HnswIndex.cpp alone: hnswlib's headers define globals, so they may
// be compiled into one translation unit only (like HnswSearch.h).
#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace mvr::ann {

struct RelinkStats {
    std::int64_t unreachableBefore = 0; // points the entry point did not reach
    std::int64_t linksAdded = 0;
    std::int64_t unreachableAfter = 0;  // > 0 only when every reachable list was full
};

// Until every point is reachable: takes the first unreachable point u (internal id order), links
// it from the nearest reachable point with a free layer-0 slot (among u's graph search results,
// else among up to 4096 evenly spaced reachable points) and, if u has a free slot and no link to
// a reachable point, links u back to it; then everything reachable from u counts as reached.
// Adds links only (no existing link is replaced), so no reachable point becomes unreachable.
// Deterministic (no threads, no randomness). Call after the build, before any search.
inline RelinkStats relinkUnreachable(hnswlib::HierarchicalNSW<float>& a);

namespace relink_detail {

using Hnsw = hnswlib::HierarchicalNSW<float>;
using Id = hnswlib::tableint;

struct Layer0 {
    Hnsw& a;
    unsigned count(Id i) const { return a.getListCount(a.get_linklist0(i)); }
    Id* links(Id i) const { return reinterpret_cast<Id*>(a.get_linklist0(i) + 1); }
    bool hasRoom(Id i) const { return count(i) < a.maxM0_; }
    void add(Id from, Id to) const {
        auto* list = a.get_linklist0(from);
        const unsigned c = a.getListCount(list);
        reinterpret_cast<Id*>(list + 1)[c] = to;
        a.setListCount(list, static_cast<unsigned short>(c + 1));
    }
    float dist(Id i, Id j) const {
        return a.fstdistfunc_(a.getDataByInternalId(i), a.getDataByInternalId(j), a.dist_func_param_);
    }
};

// Marks everything reachable from `start` along layer-0 links; returns how many were new.
inline std::int64_t flood(const Layer0& g, Id start, std::vector<std::uint8_t>& seen) {
    if (seen[start]) return 0;
    std::vector<Id> queue{start};
    seen[start] = 1;
    for (std::size_t h = 0; h < queue.size(); ++h) {
        const Id* l = g.links(queue[h]);
        for (unsigned j = 0, c = g.count(queue[h]); j < c; ++j)
            if (!seen[l[j]]) {
                seen[l[j]] = 1;
                queue.push_back(l[j]);
            }
    }
    return std::int64_t(queue.size());
}

} // namespace relink_detail

inline RelinkStats relinkUnreachable(hnswlib::HierarchicalNSW<float>& a) {
    using namespace relink_detail;
    RelinkStats st;
    const std::size_t n = a.cur_element_count;
    if (n == 0) return st;
    const Layer0 g{a};
    std::vector<std::uint8_t> seen(n, 0);
    std::int64_t reached = flood(g, a.enterpoint_node_, seen);
    st.unreachableBefore = std::int64_t(n) - reached;
    std::int64_t fullScanFailedAt = -1;
    for (Id u = 0; u < n && reached < std::int64_t(n); ++u) {
        if (seen[u]) continue;
        Id best = std::numeric_limits<Id>::max();
        float bestDist = std::numeric_limits<float>::infinity();
        auto consider = [&](Id r) {
            if (r == u || !seen[r] || !g.hasRoom(r)) return;
            const float d = g.dist(u, r);
            if (d < bestDist || (d == bestDist && r < best)) best = r, bestDist = d;
        };
        auto found = a.searchKnn(a.getDataByInternalId(u), 16);
        for (; !found.empty(); found.pop()) {
            const auto it = a.label_lookup_.find(found.top().second);
            if (it != a.label_lookup_.end()) consider(it->second);
        }
        if (best == std::numeric_limits<Id>::max()) {
            const std::size_t stride = std::max<std::size_t>(1, n / 4096);
            for (std::size_t r = 0; r < n; r += stride) consider(Id(r));
            // A full scan only when the reachable set grew since the last one that found no room
            // (otherwise it would find none again): at most one per reachable-set size.
            if (best == std::numeric_limits<Id>::max() && reached != fullScanFailedAt)
                for (std::size_t r = 0; r < n && best == std::numeric_limits<Id>::max(); ++r) consider(Id(r));
        }
        if (best == std::numeric_limits<Id>::max()) { // every reachable list is full
            fullScanFailedAt = reached;
            continue;
        }
        g.add(best, u);
        ++st.linksAdded;
        bool linksOut = false;
        for (unsigned j = 0, c = g.count(u); j < c; ++j) linksOut = linksOut || seen[g.links(u)[j]];
        if (!linksOut && g.hasRoom(u)) {
            g.add(u, best);
            ++st.linksAdded;
        }
        reached += flood(g, u, seen);
    }
    st.unreachableAfter = std::int64_t(n) - reached;
    return st;
}

} // namespace mvr::ann
