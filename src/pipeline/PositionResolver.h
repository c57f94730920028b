#pragma once
// Turns collected samples (voxel-space position, D-vector, mask weight) into normalised embedding
// positions: classify (air / tight cell / corner / search), one batched neighbour search for all
// samples that need it, then the PositionEstimator. Shared by the per-frame pipeline and the
// camera-independent PositionField, so both resolve a point identically.
//
// Strategies (FullDataParams), each switchable:
//  * skipMasked: air samples (weight < ½) are not searched. Off, they are searched like the
//    reference plugin searched every sample, and then discarded — same image, reference cost.
//  * skipTightCells: samples in a TightCellMap cell take the trilinear interpolation of their
//    corners' own normalised positions (the `embedded` mode's position).
//  * seedFromCorner: hnswlib (and the other backends behind NeighborIndex) cannot start a search
//    from a given entry point, so the seed is used as an acceptance test instead: when the nearest
//    unmasked corner voxel lies within τ = tightCellDataEps · spread of the sample in data space,
//    and the corners within τ of that nearest one agree in the embedding (all within
//    tightCellEmbeddingEps of their mean), the nearest k of them are taken as the neighbours and
//    the search is skipped. Corners of the other side of a boundary do not vote; a sample between
//    clusters (no corner within τ), or whose near corners scatter in the embedding (noisy real
//    data: measured on fmri1, accepting without that check cost 9–17 % of the TF regions), is
//    searched. (Adding the corners to the index's answer as
//    extra candidates was measured too: no change in error at 128³, +0.1 % agreement at 16³, and
//    ≈ 0.5 s per 512² frame; dropped.) (A truly seeded variant — the k nearest among the
//    pooled neighbourhoods of the corner voxels, one index search per voxel — was measured on the
//    128³ phantom: no faster per frame and 3× the region error of searching, because the exact
//    neighbours of a mixture often belong to a third cluster; it was removed.) Not used where the
//    searches are exact and shared per cell (below): there it saved 3–19 % of the time on the
//    real scenes and cost 0.4–0.5 % of the TF regions.
//  * mixtureSearch: with a faiss Flat index (SearchResources::mixture), the searched rows of a cell
//    with enough of them get exact neighbours from ann::MixtureSearch over the cell's corners; in
//    cells without a masked corner each box of rows (the cell, its halves per axis, …) scans only
//    the points MixtureSearch::restrict keeps for it (the same neighbours).
#include "core/RenderSettings.h"
#include "core/Volume.h"
#include "pipeline/PositionEstimator.h"
#include "pipeline/SampleClass.h"
#include "pipeline/SearchResources.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <utility>
#include <vector>

namespace mvr::pipeline {

struct ResolveTimings {
    double classifySeconds = 0, searchSeconds = 0, estimateSeconds = 0;
    ResolveTimings& operator+=(const ResolveTimings& o) {
        classifySeconds += o.classifySeconds;
        searchSeconds += o.searchSeconds;
        estimateSeconds += o.estimateSeconds;
        return *this;
    }
};

class PositionResolver {
public:
    // References must outlive the resolver.
    PositionResolver(const Volume& volume, const SearchResources& resources, const FullDataParams& params);

    // n rows: points[i] (voxel space), values + i·D, weights[i] → out[i] (kAirPosition for air)
    // and, when `classes` is given, the class of every row.
    void resolve(std::int64_t n, const glm::dvec3* points, const float* values, const float* weights,
                 glm::vec2* out, SampleClass* classes, ResolveCounts& counts, ResolveTimings& timings);

    // The neighbours (labels and squared distances, k per row) the last resolve() searched, in
    // the order of its query rows; for the benchmark's exact reference.
    const std::vector<std::int64_t>& lastLabels() const { return labels_; }

    // Estimates from k sorted neighbour rows (labels −1 skipped). Returns false if none is valid.
    static bool estimateFromRow(const PositionEstimator& est, const LabelPositions& positions,
                                const std::int64_t* labels, const float* sqDist, int k, glm::dvec2& out);

private:
    // Exact searches of the query rows by cell (SearchResources::mixture), reading each row's data
    // from `values`: rows of cells with enough of them get their neighbours here (byCell_ = 1,
    // counted in counts.byCell / inSubBox); returns how many rows are left.
    std::int64_t searchByCell(std::int64_t nq, const glm::dvec3* points, const float* values, ResolveCounts& counts);
    // FullDataParams::refineSpread: the searched rows whose neighbours spread wider are searched
    // again at ef refineEf (their labels_ / dist_ replaced); returns how many.
    std::int64_t refine(std::int64_t nq, int k, int d, const LabelPositions& positions);

    const Volume& volume_;
    const SearchResources& res_;
    FullDataParams params_;
    PositionEstimator estimator_;
    std::vector<std::uint8_t> cls_;
    std::vector<std::int64_t> queryRow_;
    std::vector<float> queries_; // the rows the index searches, contiguous (restRow_ order)
    std::vector<std::int64_t> restRow_; // query row of each of them
    std::vector<std::int64_t> labels_;
    std::vector<float> dist_;
    std::vector<std::pair<std::int64_t, std::int64_t>> cellRows_; // (cell, query row), sorted
    std::vector<std::pair<std::size_t, std::size_t>> groups_;     // [begin, end) in cellRows_
    std::vector<std::uint8_t> byCell_;
    std::vector<float> restQueries_, restDist_; // refine()'s rows; the rows searchByCell left
    std::vector<std::int64_t> restLabels_, redo_;
};

} // namespace mvr::pipeline
