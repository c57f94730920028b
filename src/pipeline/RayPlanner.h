#pragma once
// Plans a full-data frame: the analytic ray of every pixel (Camera::pixelRay, clipped by
// core/RayGeometry's slab test, sample count by core/RayGeometry::sampleCount — the one function
// the collectors and compositors also use), and batches under a memory budget.
//
// Progressive order: pixels are visited in a fixed ordered-dither sequence — the 6-bit Morton
// index of (x mod 8, y mod 8), bit-reversed, then tile by tile — so every prefix of the plan, and
// hence every batch, is spread evenly over the screen: the first batch already shows a coarse
// version of the whole image instead of a stripe. Rays that miss the clipped box are not planned
// at all (they cost nothing and stay background).
#include "pipeline/RayBatch.h"
#include "pipeline/RayPlan.h"

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

struct BatchLimits {
    std::int64_t memoryBudgetBytes = 32ll << 20; // in-flight collection/search memory per batch
    std::int64_t bytesPerSample = 64;             // bytesPerInFlightSample(D, k)
    // Cap on all planned samples of one batch (its positions are uploaded as one buffer; keep it
    // under the GPU's SSBO binding limit): samples × 8 bytes ≤ this.
    std::int64_t maxPositionBytes = 64ll << 20;
    // Samples per ray per wave (front-to-back slices for early ray termination); 0 = whole rays.
    std::int32_t waveLength = 0;
};

class RayPlanner {
public:
    // Throws std::invalid_argument for a non-positive size or step, or an empty volume extent.
    static RayPlan plan(const ViewSpec& view);
    // Batches of consecutive rays; every ray is in exactly one batch; no batch is empty; an empty
    // plan gives no batches (callers must not index into an empty list, docs/decisions.md D10).
    static std::vector<RayBatch> batches(const RayPlan& plan, const BatchLimits& limits);
    // The rays `indices` (ascending) of `plan`, with firstSample renumbered: a sub-plan for the
    // benchmark's seeded subsets of rays.
    static RayPlan subset(const RayPlan& plan, const std::vector<std::size_t>& indices);
    // Rank of pixel (x, y) in the progressive order within its 8×8 tile (0 … 63).
    static int ditherRank(int x, int y);
};

} // namespace mvr::pipeline
