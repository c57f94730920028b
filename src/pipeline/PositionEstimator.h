#pragma once
// k neighbours in data space → one normalised 2-D embedding position (the reference plugin's
// estimate with the fixes of docs/decisions.md D22):
//
//  1. Missing neighbours (label −1, the backends' "fewer than k found") are dropped, never used as
//     an index. No neighbour left → no position (the caller treats the sample as air).
//  2. Optional MST filter (k > 1): the minimum spanning tree of the candidates' 2-D positions in
//     normalised embedding units [0,1]² (so the slack means the same at any embedding scale);
//     edges longer than (shortest MST edge + slack) are cut and the largest remaining component is
//     kept. Cutting a minimum spanning tree at a threshold leaves exactly the components of the
//     graph of all pairs within the threshold (single-linkage), so the result does not depend on
//     which of several equal-weight trees Prim finds. Equal-sized components: the one holding the
//     smallest label wins (a property of the input, not of hash-map iteration order).
//  3. Aggregation over the kept candidates:
//     * weighted mean, w = 1/(d + ε) with d the true (not squared) Euclidean data distance and
//       ε = 1e-3 · (largest kept d): ε scales with the data, so multiplying all values by c leaves
//       the weights' ratios unchanged (the reference's 1/(d² + 1) did not). An exact hit (d = 0)
//       gets weight 1/ε, i.e. it dominates by a factor ≥ 1000 without dividing by zero; if every
//       kept d is 0 the weights are equal.
//     * median: component-wise (mean of the two middle values for an even count);
//     * nearest: the first kept candidate (rows come sorted by (distance, label)).
//
// Pure and deterministic: the same candidates give the same bits.
#include "core/RenderSettings.h"

#include <glm/vec2.hpp>

#include <cstdint>
#include <span>

namespace mvr::pipeline {

struct EstimatorParams {
    Aggregation aggregation = Aggregation::WeightedMean;
    bool mstFilter = true;
    double mstSlack = 0.02; // normalised embedding units
    static EstimatorParams from(const FullDataParams& p) { return {p.aggregation, p.mstFilter, p.mstSlack}; }
    bool operator==(const EstimatorParams&) const = default;
};

struct Candidate {
    std::int64_t label = -1;
    double distance = 0.0; // true Euclidean distance in data space
    glm::dvec2 position{0.0}; // normalised embedding position
};

class PositionEstimator {
public:
    static constexpr int kMaxCandidates = 256;
    static constexpr double kRelativeEpsilon = 1e-3;

    explicit PositionEstimator(EstimatorParams p = {}) : p_(p) {}
    const EstimatorParams& params() const { return p_; }

    // `candidates` sorted by (distance, label), none missing. Returns false for an empty list.
    bool estimate(std::span<const Candidate> candidates, glm::dvec2& out) const;

    // Indices (into `candidates`) the MST filter keeps, ascending; all of them when the filter is
    // off or fewer than 2 candidates. Exposed for tests.
    int filter(std::span<const Candidate> candidates, int* keep) const;

private:
    EstimatorParams p_;
};

} // namespace mvr::pipeline
