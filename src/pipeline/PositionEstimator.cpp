#include "pipeline/PositionEstimator.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mvr::pipeline {

namespace {

int findRoot(int* parent, int i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

} // namespace

int PositionEstimator::filter(std::span<const Candidate> c, int* keep) const {
    const int n = int(std::min<std::size_t>(c.size(), kMaxCandidates));
    if (!p_.mstFilter || n < 3) {
        // Two candidates: one edge, which is the shortest edge itself and is never cut.
        for (int i = 0; i < n; ++i) keep[i] = i;
        return n;
    }
    // Prim's MST on the complete graph of 2-D distances (O(n²), n ≤ 256).
    std::array<double, kMaxCandidates> best;
    std::array<int, kMaxCandidates> from;
    // Only the first n entries of these kMaxCandidates-sized arrays are used, and only they are
    // initialised (a row has a handful of candidates; filling all 256 cost more than the tree).
    std::array<bool, kMaxCandidates> inTree;
    std::fill_n(inTree.begin(), n, false);
    std::array<double, kMaxCandidates> edgeLen;
    std::array<int, kMaxCandidates> edgeA, edgeB;
    int edges = 0;
    std::fill_n(best.begin(), n, std::numeric_limits<double>::infinity());
    inTree[0] = true;
    for (int j = 1; j < n; ++j) {
        best[std::size_t(j)] = glm::length(c[std::size_t(j)].position - c[0].position);
        from[std::size_t(j)] = 0;
    }
    for (int step = 1; step < n; ++step) {
        int pick = -1;
        for (int j = 0; j < n; ++j)
            if (!inTree[std::size_t(j)] && (pick < 0 || best[std::size_t(j)] < best[std::size_t(pick)])) pick = j;
        inTree[std::size_t(pick)] = true;
        edgeLen[std::size_t(edges)] = best[std::size_t(pick)];
        edgeA[std::size_t(edges)] = from[std::size_t(pick)];
        edgeB[std::size_t(edges)] = pick;
        ++edges;
        for (int j = 0; j < n; ++j) {
            if (inTree[std::size_t(j)]) continue;
            const double d = glm::length(c[std::size_t(j)].position - c[std::size_t(pick)].position);
            if (d < best[std::size_t(j)]) {
                best[std::size_t(j)] = d;
                from[std::size_t(j)] = pick;
            }
        }
    }
    double shortest = std::numeric_limits<double>::infinity();
    for (int e = 0; e < edges; ++e) shortest = std::min(shortest, edgeLen[std::size_t(e)]);
    const double threshold = shortest + p_.mstSlack;
    std::array<int, kMaxCandidates> parent;
    for (int i = 0; i < n; ++i) parent[std::size_t(i)] = i;
    for (int e = 0; e < edges; ++e) {
        if (edgeLen[std::size_t(e)] > threshold) continue;
        const int a = findRoot(parent.data(), edgeA[std::size_t(e)]), b = findRoot(parent.data(), edgeB[std::size_t(e)]);
        if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
    }
    // Component sizes and smallest label per component.
    std::array<int, kMaxCandidates> size;
    std::fill_n(size.begin(), n, 0);
    std::array<std::int64_t, kMaxCandidates> minLabel;
    std::fill_n(minLabel.begin(), n, std::numeric_limits<std::int64_t>::max());
    for (int i = 0; i < n; ++i) {
        const int r = findRoot(parent.data(), i);
        ++size[std::size_t(r)];
        minLabel[std::size_t(r)] = std::min(minLabel[std::size_t(r)], c[std::size_t(i)].label);
    }
    int bestRoot = -1;
    for (int i = 0; i < n; ++i) {
        if (size[std::size_t(i)] == 0) continue;
        if (bestRoot < 0 || size[std::size_t(i)] > size[std::size_t(bestRoot)] ||
            (size[std::size_t(i)] == size[std::size_t(bestRoot)] &&
             minLabel[std::size_t(i)] < minLabel[std::size_t(bestRoot)]))
            bestRoot = i;
    }
    int m = 0;
    for (int i = 0; i < n; ++i)
        if (findRoot(parent.data(), i) == bestRoot) keep[m++] = i;
    return m;
}

bool PositionEstimator::estimate(std::span<const Candidate> c, glm::dvec2& out) const {
    if (c.empty()) return false;
    std::array<int, kMaxCandidates> keep;
    const int m = filter(c, keep.data());
    if (m == 0) return false;
    switch (p_.aggregation) {
    case Aggregation::Nearest: out = c[std::size_t(keep[0])].position; return true;
    case Aggregation::Median: {
        std::array<double, kMaxCandidates> xs, ys;
        for (int i = 0; i < m; ++i) {
            xs[std::size_t(i)] = c[std::size_t(keep[std::size_t(i)])].position.x;
            ys[std::size_t(i)] = c[std::size_t(keep[std::size_t(i)])].position.y;
        }
        auto med = [m](std::array<double, kMaxCandidates>& v) {
            std::sort(v.begin(), v.begin() + m);
            return (m % 2) ? v[std::size_t(m / 2)] : 0.5 * (v[std::size_t(m / 2 - 1)] + v[std::size_t(m / 2)]);
        };
        out = {med(xs), med(ys)};
        return true;
    }
    case Aggregation::WeightedMean: {
        double dmax = 0.0;
        for (int i = 0; i < m; ++i) dmax = std::max(dmax, c[std::size_t(keep[std::size_t(i)])].distance);
        const double eps = kRelativeEpsilon * dmax;
        glm::dvec2 acc(0.0);
        double wsum = 0.0;
        for (int i = 0; i < m; ++i) {
            const Candidate& k = c[std::size_t(keep[std::size_t(i)])];
            const double w = dmax > 0.0 ? 1.0 / (k.distance + eps) : 1.0;
            acc += w * k.position;
            wsum += w;
        }
        out = acc / wsum;
        return true;
    }
    }
    return false;
}

} // namespace mvr::pipeline
