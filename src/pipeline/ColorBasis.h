#pragma once
// Colour-only TF edits in `full` mode without re-compositing (the CPU compositing path).
//
// With the opacities fixed, the `full` composite of a ray is linear in the colour-TF raster's RGB
// (front-to-back weights, ERT and the bilinear lookup depend on alpha only), and that raster is
// linear in the regions' RGB colours (SourceOver with fixed alphas; empty texels are black). So
//     pixel.rgb = Σ_r W_r · colour_r,
// where W_r is the composite of the same ray over the "basis" raster of region r (r's colour
// white, every other region black, all alphas as they are). The basis rasters are built three
// regions at a time (as R, G, B), so ⌈M/3⌉ composite passes give every W_r of a ray, and a colour
// edit then costs M multiply-adds per pixel instead of a pass over every sample. Whether stored
// weights still hold is decided exactly: they were composited over basis rasters equal to the
// current ones (the positions of those rays unchanged — the caller tracks that per batch).
#include "core/TfTextures.h"
#include "core/TransferFunction.h"
#include "pipeline/PositionCache.h"

#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class ColorBasis {
public:
    // Above this many regions the per-ray weights (M floats) cost more than they save.
    static constexpr int kMaxRegions = 24;

    // ⌈M/3⌉ rasters: image q has region 3q+j in channel j (white in that channel), others black.
    static std::vector<ColorTfImage> rasterize(const TransferFunction& tf, int size);

    // Makes the basis match `tf` (size: the colour raster's). Returns false when it changed, i.e.
    // every stored weight is stale (also when the region count or the ray count changed).
    bool update(const TransferFunction& tf, int size, std::size_t rays);
    bool usable() const { return regions_ >= 1 && regions_ <= kMaxRegions; }
    // The ray count of the last update (a new run may have another: update again).
    std::size_t rays() const { return rays_; }
    int regions() const { return regions_; }

    // Composites rays [begin, end) of `cache` over every basis raster and stores their weights.
    void composite(const PositionCache& cache, std::size_t begin, std::size_t end, double step, double ert);
    // The pixel of `ray` (premultiplied colour, alpha) for the region colours of `tf` — the
    // composite of the current raster up to rounding.
    glm::dvec4 pixel(std::size_t ray, const TransferFunction& tf) const;

private:
    int regions_ = 0, passes_ = 0;
    std::size_t rays_ = 0;
    std::vector<ColorTfImage> basis_;
    std::vector<float> weights_; // rays × 3·passes (channel j of pass q = region 3q+j)
    std::vector<float> alpha_;   // rays
};

} // namespace mvr::pipeline
