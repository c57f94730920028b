#include "ann/KdTreeIndex.h"

#include "ann/IndexFile.h"
#include "ann/ThreadCount.h"
#include "ann/WideClones.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

// The leaf scan runs eight lanes wide with AVX2 (checked at load time; the default clone is SSE2).

namespace mvr::ann {

namespace {

constexpr int kLeaf = KdTreeIndex::kLeafSize;
// A cell is skipped when its lower bound exceeds the k-th distance by more than this (relative):
// far above the float rounding of either, so no true neighbour (or tie) is ever pruned.
constexpr double kSlack = 1e-5;

struct Best {
    float dist;
    std::int64_t label;
    std::int64_t id;
};
inline bool better(float da, std::int64_t la, const Best& b) { return da < b.dist || (da == b.dist && la < b.label); }

// Squared distances of one query to the kLeaf (padded) points of a leaf, each summed in float in
// dimension order: ExactIndex::squaredDistance lane by lane.
MVR_WIDE_CLONES void leafDistances(const float* q, const float* block, int d, float* out) {
    std::fill_n(out, kLeaf, 0.f);
    for (int j = 0; j < d; ++j) {
        const float qj = q[j];
        const float* col = block + std::size_t(j) * kLeaf;
        for (int p = 0; p < kLeaf; ++p) {
            const float t = qj - col[p];
            out[p] += t * t;
        }
    }
}

struct Searcher {
    const std::vector<KdTreeIndex::Node>& nodes;
    const float* leafData;
    const std::int64_t* slotId;
    const std::int64_t* labelOfId;
    int d, k;
    const float* q = nullptr;
    Best* best = nullptr;
    int count = 0;

    double worst() const { return count < k ? std::numeric_limits<double>::infinity() : double(best[k - 1].dist); }

    void offer(float dist, std::int64_t id) {
        const std::int64_t label = labelOfId[id];
        if (count == k && !better(dist, label, best[k - 1])) return;
        int at = count < k ? count++ : k - 1;
        while (at > 0 && better(dist, label, best[at - 1])) {
            best[at] = best[at - 1];
            --at;
        }
        best[at] = {dist, label, id};
    }

    // Visits the subtree whose cell is at least `mind` from q; o = per-dimension squared offsets,
    // restored on return (so they are all 0 again after the root's visit).
    void visit(std::int32_t node, double mind, double* o) {
        const KdTreeIndex::Node& nd = nodes[std::size_t(node)];
        if (nd.dim < 0) {
            float dist[kLeaf];
            leafDistances(q, leafData + std::size_t(nd.low) * std::size_t(d) * kLeaf, d, dist);
            const double w = worst();
            for (std::int64_t s = nd.begin; s < nd.end; ++s) {
                const float ds = dist[s - nd.begin];
                if (double(ds) <= w) offer(ds, slotId[s]);
            }
            return;
        }
        const double v = q[nd.dim];
        const double toLow = v - double(nd.lowMax);   // > 0: q is above the low side
        const double toHigh = double(nd.highMin) - v; // > 0: q is below the high side
        const bool lowFirst = toLow < toHigh;
        const double cut = lowFirst ? (toHigh > 0 ? toHigh * toHigh : 0.0) : (toLow > 0 ? toLow * toLow : 0.0);
        visit(lowFirst ? nd.low : nd.high, mind, o);
        // The far child with its tighter bound, then the offset restored.
        const double old = o[nd.dim], tighter = std::max(cut, old);
        const double farMind = mind - old + tighter;
        if (farMind > worst() * (1.0 + kSlack)) return;
        o[nd.dim] = tighter;
        visit(lowFirst ? nd.high : nd.low, farMind, o);
        o[nd.dim] = old;
    }
};

} // namespace

KdTreeIndex::~KdTreeIndex() = default;

KdTreeIndex::Tree KdTreeIndex::makeTree(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    ProgressReporter report(progress, "tree", n);
    Tree t;
    std::vector<std::int64_t> idx(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) idx[std::size_t(i)] = i;
    auto at = [&](std::int64_t id, int j) { return data[std::size_t(id) * std::size_t(d) + std::size_t(j)]; };
    struct Pending {
        std::int32_t node;
        std::int64_t lo, hi;
        int depth;
    };
    std::vector<Pending> stack;
    t.nodes.push_back({});
    stack.push_back({0, 0, n, 1});
    std::vector<float> lo(static_cast<std::size_t>(d)), hi(static_cast<std::size_t>(d));
    std::int64_t placed = 0;
    while (!stack.empty()) {
        const Pending p = stack.back();
        stack.pop_back();
        t.depth = std::max(t.depth, p.depth);
        const std::int64_t cnt = p.hi - p.lo;
        if (cnt <= kLeaf) {
            Node& leaf = t.nodes[std::size_t(p.node)];
            leaf.dim = -1;
            leaf.low = std::int32_t(t.leaves++);
            leaf.begin = p.lo;
            leaf.end = p.hi;
            placed += cnt;
            report.update(placed);
            continue;
        }
        std::fill(lo.begin(), lo.end(), std::numeric_limits<float>::infinity());
        std::fill(hi.begin(), hi.end(), -std::numeric_limits<float>::infinity());
        for (std::int64_t s = p.lo; s < p.hi; ++s)
            for (int j = 0; j < d; ++j) {
                const float v = at(idx[std::size_t(s)], j);
                lo[std::size_t(j)] = std::min(lo[std::size_t(j)], v);
                hi[std::size_t(j)] = std::max(hi[std::size_t(j)], v);
            }
        int dim = 0;
        for (int j = 1; j < d; ++j)
            if (hi[std::size_t(j)] - lo[std::size_t(j)] > hi[std::size_t(dim)] - lo[std::size_t(dim)]) dim = j;
        const std::int64_t mid = p.lo + cnt / 2;
        // Equal values are ordered by id, so the split is the same on every run and platform.
        std::nth_element(idx.begin() + p.lo, idx.begin() + mid, idx.begin() + p.hi, [&](std::int64_t a, std::int64_t b) {
            const float va = at(a, dim), vb = at(b, dim);
            return va < vb || (va == vb && a < b);
        });
        float lowMax = -std::numeric_limits<float>::infinity();
        for (std::int64_t s = p.lo; s < mid; ++s) lowMax = std::max(lowMax, at(idx[std::size_t(s)], dim));
        const auto low = std::int32_t(t.nodes.size()), high = low + 1;
        t.nodes.push_back({});
        t.nodes.push_back({});
        Node& nd = t.nodes[std::size_t(p.node)];
        nd.dim = dim;
        nd.lowMax = lowMax;
        nd.highMin = at(idx[std::size_t(mid)], dim);
        nd.low = low;
        nd.high = high;
        nd.begin = p.lo;
        nd.end = p.hi;
        stack.push_back({high, mid, p.hi, p.depth + 1});
        stack.push_back({low, p.lo, mid, p.depth + 1});
    }
    t.leafData.assign(std::size_t(t.leaves) * std::size_t(d) * kLeaf, 0.f);
    for (const Node& nd : t.nodes) {
        if (nd.dim >= 0) continue;
        float* block = t.leafData.data() + std::size_t(nd.low) * std::size_t(d) * kLeaf;
        for (std::int64_t s = nd.begin; s < nd.end; ++s)
            for (int j = 0; j < d; ++j) block[std::size_t(j) * kLeaf + std::size_t(s - nd.begin)] = at(idx[std::size_t(s)], j);
    }
    t.slotId = std::move(idx);
    report.finish();
    return t;
}

void KdTreeIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    tree_ = makeTree(data, n, d, progress);
}

void KdTreeIndex::searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                             int threads) const {
    const int d = dims();
    const int t = int(std::max<std::int64_t>(1, std::min<std::int64_t>(resolveThreads(threads), (nq + 63) / 64)));
    const std::int64_t* labelOfId = labels().data();
#pragma omp parallel num_threads(t)
    {
        std::vector<Best> best(static_cast<std::size_t>(k));
        std::vector<double> offsets(std::size_t(d), 0.0);
        Searcher s{tree_.nodes, tree_.leafData.data(), tree_.slotId.data(), labelOfId, d, k};
        s.best = best.data();
#pragma omp for schedule(dynamic, 64)
        for (std::int64_t q = 0; q < nq; ++q) {
            s.q = queries + std::size_t(q) * std::size_t(d);
            s.count = 0;
            s.visit(0, 0.0, offsets.data()); // leaves `offsets` all 0 again
            for (int j = 0; j < k; ++j) {
                const std::size_t o = std::size_t(q) * std::size_t(k) + std::size_t(j);
                ids[o] = j < s.count ? best[std::size_t(j)].id : -1;
                sqDist[o] = j < s.count ? best[std::size_t(j)].dist : std::numeric_limits<float>::infinity();
            }
        }
    }
}

void KdTreeIndex::writePayload(std::FILE* f, const std::filesystem::path&) const {
    // The points in id order; load rebuilds the (deterministic) tree from them.
    const int d = dims();
    std::vector<float> points(std::size_t(size()) * std::size_t(d));
    for (const Node& nd : tree_.nodes) {
        if (nd.dim >= 0) continue;
        const float* block = tree_.leafData.data() + std::size_t(nd.low) * std::size_t(d) * kLeaf;
        for (std::int64_t s = nd.begin; s < nd.end; ++s)
            for (int j = 0; j < d; ++j)
                points[std::size_t(tree_.slotId[std::size_t(s)]) * std::size_t(d) + std::size_t(j)] =
                    block[std::size_t(j) * kLeaf + std::size_t(s - nd.begin)];
    }
    IndexFile::writeAll(f, points.data(), points.size() * sizeof(float), "<kdtree payload>");
}

void KdTreeIndex::readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) {
    if (bytes != std::uint64_t(n) * std::uint64_t(d) * sizeof(float)) throw std::runtime_error("kdtree payload has wrong size");
    std::vector<float> points(std::size_t(n) * std::size_t(d));
    IndexFile::readAll(f, points.data(), bytes, "<kdtree payload>");
    tree_ = makeTree(points.data(), n, d, {});
}

std::size_t KdTreeIndex::implMemoryBytes() const {
    return tree_.nodes.capacity() * sizeof(Node) + tree_.leafData.capacity() * sizeof(float) +
           tree_.slotId.capacity() * sizeof(std::int64_t);
}

void KdTreeIndex::clearImpl() { tree_ = {}; }

} // namespace mvr::ann
