#pragma once
// Exact k-nearest neighbours for the benchmark's ground truth, fast enough for 10⁵ queries over
// 10⁶ voxels on two cores. Brute force (faiss IndexFlatL2, ann::ExactIndex) manages ≈ 200–400
// queries/s at N ≈ 670k, D = 8 here.
//
// Up to kKdTreeMaxDims dimensions this is ann::KdTreeIndex (same answers): on the 128³ × 8
// phantom's 124 k truth queries 6.3 s against 76.6 s for the pivots below; on the real scenes
// (D 40 / 102, ≤ 2 000 points) the pivots were 1.8× / 3.9× faster than the tree.
//
// Above it, the search prunes with the triangle inequality:
//
// The points are grouped around C ≈ 2√N pivots (a seeded random sample of the points; every point
// joins its nearest pivot), each group with its radius R_g = max |x − p_g|. For a query q a group
// can only hold a point closer than r if |q − p_g| − R_g < r, so the groups are visited by that
// lower bound and the search stops as soon as the bound exceeds the current k-th distance. Nothing
// is approximated: the answer is exact (the bound is loosened by a relative 1e-5 so float rounding
// in it can never prune a true neighbour). Distances are summed in float in dimension order like
// ann::ExactIndex; ties go to the smaller label; rows are sorted by (distance, label).
#include "ann/KdTreeIndex.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mvr::bench {

class ExactKnn {
public:
    // n row-major points of dimension d with their labels. threads 0 = all cores.
    ExactKnn(const float* points, std::int64_t n, int d, std::vector<std::int64_t> labels, int threads = 0);
    // k neighbours per query: labels (−1 past n) and squared distances.
    void search(const float* queries, std::int64_t nq, int k, std::int64_t* outLabels, float* outSqDist) const;
    static constexpr int kKdTreeMaxDims = 16;
    // "k-d tree, L leaves" or "G pivot groups", for the log.
    std::string method() const;

private:
    std::unique_ptr<ann::KdTreeIndex> tree_;
    int d_;
    int threads_;
    std::vector<float> points_;  // reordered by group
    std::vector<std::int64_t> labels_;
    std::vector<std::int64_t> start_; // group g = points [start_[g], start_[g+1])
    std::vector<std::int64_t> pivots_;
    std::vector<float> pivotData_;
    std::vector<double> radius_;
};

} // namespace mvr::bench
