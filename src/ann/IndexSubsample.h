#pragma once
// A representative subset of the unique voxel vectors (VoxelIndexSource) for the full-data index
// (FullDataParams::indexSubsample): the index is then built over M < N points, each a real voxel
// with its real embedding position, so a search returns voxels and positions as before, only from
// fewer candidates.
//
//  * random: M of the N points, drawn without replacement by a seeded partial Fisher–Yates
//    shuffle (std::mt19937_64: the same picks on every platform).
//  * kmeans: Lloyd k-means (faiss::Clustering, 10 iterations, seeded) with every centroid replaced
//    by its nearest member (its medoid, ties by the smaller point number). One level up to
//    kFlatKMeansMax centroids; above, two levels so the cost stays ~ N·√M·D per iteration instead
//    of N·M·D: √M coarse clusters, then each coarse cluster split into its share of M (largest
//    remainders, at least one per non-empty cluster). A cluster left empty gives no point, so M is
//    a target; the picks are distinct (one per cluster) and the same for the same seed, data and
//    thread count.
//  * auto: off up to kAutoSubsampleAbove unique points (every reference image and regression case
//    is far below it), above it kAutoMethod at FullDataParams::indexSubsampleFraction. The numbers
//    behind the rule: src/ann/README.md ("A subsampled index").
#include "ann/ProgressReporter.h"
#include "core/RenderSettings.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mvr::ann {

inline constexpr std::int64_t kAutoSubsampleAbove = 1'000'000;
inline constexpr IndexSubsample kAutoMethod = IndexSubsample::Random; // k-means medoids measured worse
inline constexpr std::int64_t kFlatKMeansMax = 4096;
inline constexpr std::uint64_t kSubsampleSeed = 1;

struct SubsamplePlan {
    IndexSubsample method = IndexSubsample::Off; // Off, Random or KMeans (never Auto)
    std::int64_t points = 0;                     // target M (= N when Off)
    std::uint64_t seed = kSubsampleSeed;
    bool active() const { return method != IndexSubsample::Off; }
    // "off" or e.g. "kmeans(m=250000,seed=1)": part of the index-cache key.
    std::string describe() const;
};

// The method as far as it is known before the unique count: auto is Off for a volume of at most
// kAutoSubsampleAbove non-masked voxels (the unique count is never larger), else stays Auto.
IndexSubsample effectiveSubsample(const FullDataParams& params, std::int64_t keptVoxels);

// Resolves auto and the fraction for an index of `uniquePoints` points. M = round(fraction · N),
// at least 1; a plan whose M reaches N is Off (the full index).
SubsamplePlan planSubsample(const FullDataParams& params, std::int64_t uniquePoints);

// The chosen points of `n` row-major `d`-dim vectors, ascending point numbers (0…n−1). Off: all.
std::vector<std::int64_t> chooseSubsample(const float* data, std::int64_t n, int d, const SubsamplePlan& plan,
                                          const ProgressFn& progress = {});

} // namespace mvr::ann
