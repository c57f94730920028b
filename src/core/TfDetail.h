#pragma once
// Private helpers of the TF model (not part of the public API). The point queries of
// TransferFunction and the rasterisers in TfTextures evaluate through these same functions, so a
// texel equals colorAt()/materialAt() at its centre bit for bit, whichever path produced it.
#include "core/AlphaGradient.h"
#include "core/Color.h"
#include "core/TransferFunction.h"

#include <glm/vec2.hpp>

namespace mvr::detail {

// Centre of texel i of S along one axis, in normalised embedding coordinates.
inline double texelCentre(int i, int size) { return (double(i) + 0.5) / double(size); }

// AlphaGradient::factor with the rotation's sine and cosine taken once, for per-texel use.
class GradientEval {
public:
    explicit GradientEval(const AlphaGradient& g);
    double operator()(double s, double t) const;

private:
    AlphaGradient g_;
    double cos_ = 1.0, sin_ = 0.0;
};

// A region's gradient in embedding coordinates: maps p into the region's bounds first.
class RegionGradientEval {
public:
    RegionGradientEval(const AlphaGradient& g, const glm::dvec2& boundsMin, const glm::dvec2& boundsMax)
        : eval_(g), enabled_(g.enabled), min_(boundsMin), extent_(boundsMax - boundsMin) {}
    explicit RegionGradientEval(const TfRegion& r) : RegionGradientEval(r.gradient, r.boundsMin(), r.boundsMax()) {}

    double operator()(const glm::dvec2& p) const {
        if (!enabled_) return 1.0;
        return eval_((p.x - min_.x) / extent_.x, (p.y - min_.y) / extent_.y);
    }

private:
    GradientEval eval_;
    bool enabled_;
    glm::dvec2 min_, extent_;
};

// The alpha a region contributes at a point: the global override (if on) or its own alpha,
// times the gradient in both cases.
inline float regionAlpha(const TfRegion& r, const GlobalAlpha& global, double gradientFactor) {
    const float base = global.enabled ? global.value : r.color.a;
    return float(double(base) * gradientFactor);
}

// src SourceOver dst in straight alpha; a fully transparent result has zero colour so that
// untouched and "painted with alpha 0" texels are indistinguishable.
inline Rgba sourceOver(const Rgba& src, const Rgba& dst) {
    const double as = src.a, ad = dst.a;
    const double dstWeight = ad * (1.0 - as);
    const double ao = as + dstWeight;
    if (!(ao > 0.0)) return {};
    return {float((double(src.r) * as + double(dst.r) * dstWeight) / ao),
            float((double(src.g) * as + double(dst.g) * dstWeight) / ao),
            float((double(src.b) * as + double(dst.b) * dstWeight) / ao), float(ao)};
}

} // namespace mvr::detail
