#pragma once
// Straight (non-premultiplied) RGBA in [0,1].
namespace mvr {

struct Rgba {
    float r = 0.f, g = 0.f, b = 0.f, a = 0.f;
    bool operator==(const Rgba&) const = default;
};

} // namespace mvr
