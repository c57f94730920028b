#pragma once
// Straight (non-premultiplied) RGBA in [0,1].
#include <glm/vec4.hpp>

namespace mvr {

struct Rgba {
    float r = 0.f, g = 0.f, b = 0.f, a = 0.f;
    bool operator==(const Rgba&) const = default;
};

// A ray's front-to-back accumulation acc (premultiplied: rgb = Σ wᵢ cᵢ, a = Σ wᵢ) over the
// straight background colour bg, returned straight, as every image leaves mvr (PNG). With an
// opaque background this is acc.rgb + (1 − acc.a)·bg.rgb; with a translucent one the colour is
// divided by the combined alpha, and a pixel with none is the background's colour at alpha 0 (as
// a cleared target). shaders/common/compositing.glsl's finishPixel is the same formula.
inline glm::dvec4 overBackground(const glm::dvec4& acc, const glm::dvec4& bg) {
    const double t = 1.0 - acc.a;
    const double a = acc.a + t * bg.a;
    if (!(a > 0.0)) return {bg.r, bg.g, bg.b, 0.0};
    return {(acc.r + t * bg.a * bg.r) / a, (acc.g + t * bg.a * bg.g) / a, (acc.b + t * bg.a * bg.b) / a, a};
}

} // namespace mvr
