#pragma once
// Exact k-NN by a k-d tree: the same answers as ExactIndex (bit-identical distances, ties by the
// smaller label), at a cost that grows with the volume of the query's k-th-neighbour ball instead
// of with n. Meant for low-dimensional data (d ≲ 16), where a graph search is approximate and no
// faster; in high dimensions a k-d tree visits most leaves and a flat scan is the better exact search.
//
// Build: deterministic, serial. A node splits its points at the median of the dimension with the
// largest extent (std::nth_element over point indices; ties of equal values by index), down to
// leaves of at most kLeafSize points. Each leaf stores its points transposed (dimension-major), so
// the distances of one query to a leaf's points are computed lane by lane, each summed in float in
// dimension order exactly like ExactIndex::squaredDistance (no FMA contraction: -ffp-contract=off).
//
// Search: depth first, the nearer child first, with the incremental per-dimension lower bound of a
// cell (Arya & Mount). A child is skipped only when its bound exceeds the current k-th distance by
// more than a relative 1e-5, so float rounding in the bound never prunes a true neighbour or an
// equal-distance point with a smaller label. Nothing is approximated.
//
// Not cached on disk (IndexCache::isCached): building is a few tenths of a second per million
// points, about what loading a cached file would cost. save/load work (the payload is the points;
// load rebuilds the tree).
#include "ann/NeighborIndex.h"

#include <cstdint>
#include <vector>

namespace mvr::ann {

class KdTreeIndex final : public NeighborIndex {
public:
    static constexpr int kLeafSize = 16;

    KdTreeIndex() = default;
    ~KdTreeIndex() override;

    AnnBackend backend() const override { return AnnBackend::KdTree; }
    std::string buildParams() const override { return "exact"; }
    void setSearchParams(const SearchParams&) override {}
    SearchParams searchParams() const override { return {}; }

    // Leaves and their depth, for tests and logs.
    std::int64_t leafCount() const { return tree_.leaves; }
    int depth() const { return tree_.depth; }

    struct Node {
        // Inner node: split dimension, the largest value on the low side and the smallest on the
        // high side of the split (the cut is anywhere between), children. Leaf: dim = −1, `low` is
        // its ordinal (its block of leafData) and [begin, end) are its slots (points in leaf order).
        std::int32_t dim = -1;
        float lowMax = 0.f, highMin = 0.f;
        std::int32_t low = -1, high = -1;
        std::int64_t begin = 0, end = 0;
    };

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    void searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                    int threads) const override;
    void writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const override;
    void readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) override;
    std::size_t implMemoryBytes() const override;
    void clearImpl() override;

private:
    struct Tree {
        std::vector<Node> nodes;      // nodes[0] is the root
        std::vector<float> leafData;  // leaf L: d rows of kLeafSize floats at L·d·kLeafSize (padded)
        std::vector<std::int64_t> slotId; // slot → internal id
        std::int64_t leaves = 0;
        int depth = 0;
    };
    static Tree makeTree(const float* data, std::int64_t n, int d, const ProgressFn& progress);

    Tree tree_;
};

} // namespace mvr::ann
