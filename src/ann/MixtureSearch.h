#pragma once
// Exact k-NN of queries that are convex sums of a few anchor vectors, x = Σ_c w_c a_c (Σ w = 1) —
// the trilinear samples of one cell are sums of its (at most 8) corner voxels. With the origin at
// a_0 (y = · − a_0), ‖x − p‖² = ‖x_y‖² − 2 Σ_{c≥1} w_c (a_c − a_0)_y · p_y + ‖p_y‖²: the (m − 1)·n
// dot products and n norms are computed once per anchor set (≈ m·n·d operations) and each query
// then costs m·n instead of d·n. For m = 8 corners and d = 40 … 102 values that is 5–13× fewer
// operations per query; it pays once a cell has more than m·d/(d − m) queries (`pays`, with a
// factor 2). Only for small point sets (the scratch is m·n floats per thread): mvr uses it where
// the search is exact anyway (faiss Flat on volumes under FullDataParams::exactMaxPoints), where
// every cell of a small volume holds hundreds of samples.
//
// Exactness: the expanded distances only choose candidates; the best k + kSlack of them are
// re-measured with ExactIndex::squaredDistance (the oracle's formula, bit for bit) and sorted by
// (distance, label). A result can differ from brute force only where more than kSlack points lie
// within the expansion's rounding (≈ 1e-7 · (‖x_y‖² + ‖p_y‖²), small near the cell) of the k-th
// distance.
#include <cstdint>
#include <vector>

namespace mvr::ann {

class MixtureSearch {
public:
    static constexpr int kMaxAnchors = 8;
    static constexpr int kMaxK = 64; // search()'s k; larger k searches per sample instead (SearchResources)
    static constexpr int kSlack = 4;
    static constexpr std::int64_t kMaxPoints = 1 << 16;
    static constexpr std::size_t kBlock = 512; // points per block of a search (stays in L1)

    // n = data.size() / d points of dimension d (row-major) with their labels.
    MixtureSearch(std::vector<float> data, int d, std::vector<std::int64_t> labels);

    // Whether `queries` queries over m anchors are cheaper this way than by scanning every point.
    static bool pays(int m, int d, std::int64_t queries) {
        return m >= 1 && m < d && double(queries) * double(d - m) > 2.0 * double(m) * double(d);
    }

    static constexpr int kMaxVertices = 8;

    struct Scratch {
        std::vector<float> dots;  // (m − 1) × n: (a_c − a_0) · (p − a_0), c ≥ 1
        std::vector<float> norms; // n: ‖p − a_0‖²
        std::vector<float> acc;   // kBlock
        std::vector<float> lo, hi;        // restrict()
        std::vector<std::uint32_t> keep; // restrict()
        float anchorSq[kMaxAnchors] = {}; // ‖a_c − a_0‖²
        int m = 0;
    };
    // The points restrict() kept, with their rows of the scratch's norms and dots (copied).
    struct Subset {
        std::vector<std::int64_t> ids; // point indices, ascending
        std::vector<float> norms;      // ids.size()
        std::vector<float> dots;       // (m − 1) × ids.size()
        int m = 0;
    };
    // Sets the anchors (m ≤ kMaxAnchors rows of d floats) of the following queries.
    void setAnchors(const float* anchors, int m, Scratch& s) const;
    // The k nearest points of the query with anchor weights w (m values summing to 1) and values x (d floats,
    // its actual vector, used for the final distances): labels and squared distances ascending,
    // missing results as (−1, +inf). 1 ≤ k ≤ kMaxK.
    // With `subset` (from restrict() for these anchors), only its points are scanned: the same
    // result for every query whose weights lie in the hull restrict() was given.
    void search(const float* w, const float* x, int k, std::int64_t* outLabels, float* outSqDist, Scratch& s,
                const Subset* subset = nullptr) const;

    // The points that can be among the k nearest of a query whose weights are a convex combination
    // of the nv ≤ kMaxVertices weight rows `vertices` (m weights each, each row summing to 1; e.g.
    // the trilinear weights of a sub-box's 8 corners). Every point ranks by Σ_c w_c ‖a_c − p‖²
    // exactly as by its distance to the query, and that is affine in the weights, so over the hull
    // it lies between its smallest and largest vertex value; the k smallest largest values bound
    // the k-th nearest everywhere in the hull, and a point whose smallest value exceeds that bound
    // (plus a rounding margin of 1e-5 of the largest value) is never among the k nearest. Scans
    // the points of `from` (a subset for a hull containing this one; null: all points) nv times.
    void restrict(const float* vertices, int nv, int k, Scratch& s, const Subset* from, Subset& out) const;

private:
    std::int64_t n_ = 0;
    int d_ = 0;
    std::vector<float> data_;
    std::vector<std::int64_t> labels_;
    std::vector<float> columns_; // d × n, the points transposed (setAnchors)
};

} // namespace mvr::ann
