#pragma once
// Pictures of the embedding for the TF editor: a log-density map in a perceptual colour map, or
// (for small N) the points themselves; and the per-region voxel counts shown on hover.
#include "core/Embedding.h"
#include "core/TransferFunction.h"

#include <QColor>
#include <QImage>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mvr::ui {

enum class ColorMap { Viridis, Magma };
// t in [0,1] (clamped); piecewise-linear through the maps' nine reference stops.
QColor colorMapAt(ColorMap m, double t);

// How masked voxels (the background, rendered as air) appear in the embedding pictures.
enum class MaskedDisplay { Hidden, Grey };

// side×side image of the normalised embedding (row 0 = top = v 1): points binned into a grid of
// about 2 px cells, colour = colorMapAt(log(1 + n) / log(1 + max n)), empty cells transparent.
// `mask` (one byte per point, empty = none): masked points are left out of the density; with
// MaskedDisplay::Grey cells holding only masked points are drawn grey (their own log scale).
// `maxCount` (if given) receives the largest count of one cell (the legend's top; 0 = no points).
QImage densityImage(const Embedding& e, int side, ColorMap m, const std::vector<std::uint8_t>& mask = {},
                    MaskedDisplay masked = MaskedDisplay::Hidden, std::uint32_t* maxCount = nullptr);
// The colour-map position of a cell holding n of at most maxCount points (n ≥ 1): as densityImage.
double densityLevel(std::uint32_t n, std::uint32_t maxCount);
// side×side image with one dot per point (meant for N ≤ kMaxPointsDisplay); masked points as above.
QImage pointsImage(const Embedding& e, int side, const std::vector<std::uint8_t>& mask = {},
                   MaskedDisplay masked = MaskedDisplay::Hidden);
inline constexpr std::int64_t kMaxPointsDisplay = 20000;

// How many embedding points (= voxels) lie inside a region's shape, cached per geometry so
// hovering stays cheap; masked voxels (rendered as air) are not counted.
class RegionVoxelCounter {
public:
    void setData(std::shared_ptr<const Embedding> e, std::vector<std::uint8_t> mask = {});
    std::int64_t count(const TfRegion& r);
    // Points that are counted at all (the embedding size minus masked voxels).
    std::int64_t total() const { return total_; }
    int cachedGeometries() const { return int(cache_.size()); }
    // Per region, the voxels it classifies (TransferFunction::materialAt: the last shown region
    // holding the point wins; a hidden region has none); masked voxels are not counted. Computed
    // once per TF material revision and embedding, then cached.
    const std::vector<std::int64_t>& classifiedCounts(const TransferFunction& tf);
    // How many times classifiedCounts actually classified the points (for tests).
    int classifications() const { return classifications_; }

private:
    std::shared_ptr<const Embedding> embedding_;
    std::vector<float> uv_; // normalised positions, interleaved
    std::vector<std::uint8_t> mask_;
    std::int64_t total_ = 0;
    std::map<std::string, std::int64_t> cache_;
    std::vector<std::int64_t> classified_;
    Revision classifiedRevision_ = 0;
    bool classifiedValid_ = false;
    int classifications_ = 0;
};

} // namespace mvr::ui
