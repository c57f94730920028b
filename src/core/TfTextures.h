#pragma once
// CPU rasterisation of a TransferFunction into the three tables the renderer samples
// (docs/decisions.md D5, D15): texel (x, r) samples the TF at the texel centre
// ((x + ½)/S, (r + ½)/S) of normalised embedding space, row 0 = minimum embedding y (y up).
//  * colour TF: S_tf² straight RGBA float (all regions SourceOver in list order)
//  * material IDs: S_mp² uint8 (0 = air, i = i-th region, the last containing region wins)
//  * transitions: 256×256 RGBA float, texel (x = to/current, y = from/previous) = T[from][to],
//    cells outside the (M+1)² table are transparent black.
#include "core/Color.h"
#include "core/TransferFunction.h"

#include <glm/vec4.hpp>

#include <cstdint>
#include <vector>

namespace mvr {

struct ColorTfImage {
    int size = 0;
    std::vector<Rgba> texels; // row-major, size²
    const Rgba& at(int x, int r) const { return texels[std::size_t(r) * std::size_t(size) + std::size_t(x)]; }
};

struct MaterialIdImage {
    int size = 0;
    std::vector<std::uint8_t> texels; // row-major, size²
    std::uint8_t at(int x, int r) const { return texels[std::size_t(r) * std::size_t(size) + std::size_t(x)]; }
};

struct TransitionImage {
    static constexpr int kSize = 256;
    std::vector<Rgba> texels = std::vector<Rgba>(std::size_t(kSize) * kSize); // (x = to, y = from)
    const Rgba& at(int to, int from) const { return texels[std::size_t(from) * kSize + std::size_t(to)]; }
};

constexpr int kColorTfSize = 512;
constexpr int kMaterialIdSize = 1024;

// Sizes must be in [1, 16384] (std::invalid_argument). Every texel is written: background is
// transparent black / air. Each region touches only the texels of its bounding box.
ColorTfImage rasterizeColorTf(const TransferFunction& tf, int size = kColorTfSize);
MaterialIdImage rasterizeMaterialIds(const TransferFunction& tf, int size = kMaterialIdSize);
TransitionImage rasterizeTransitions(const TransferFunction& tf);

// GL_LINEAR + CLAMP_TO_EDGE lookup of the colour TF at normalised (u, v), in double, filtered
// premultiplied and divided by the filtered alpha (a region's edge fades without darkening): the
// CPU twin of the shaders' lookupColorTf, used by the oracle and the full-data CPU compositor.
glm::dvec4 sampleColorTfBilinear(const ColorTfImage& tf, double u, double v);

// Nearest lookup of a normalised position (clamped to [0,1]²): texel floor(u·S), clamped to S−1.
// NaN maps to 0; size < 1 throws std::invalid_argument.
int texelIndex(double u, int size);

} // namespace mvr
