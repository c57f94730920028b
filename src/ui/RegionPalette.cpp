#include "ui/RegionPalette.h"

#include "ui/QtConvert.h"

#include <QColor>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mvr::ui {

namespace {

std::array<double, 3> toLab(const Rgba& c) {
    auto lin = [](double v) {
        v = std::clamp(v, 0.0, 1.0);
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    const double r = lin(c.r), g = lin(c.g), b = lin(c.b);
    // sRGB → XYZ (D65), normalised by the white point.
    const double x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047;
    const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    const double z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / 1.08883;
    auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; };
    const double fx = f(x), fy = f(y), fz = f(z);
    return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

// Hues every 10°, HSL saturation 200/255, lightness 95, 130, 165 (/255): saturated enough to tell
// apart on the density map, none near white or black.
const std::vector<Rgba>& candidates() {
    static const std::vector<Rgba> list = [] {
        std::vector<Rgba> out;
        for (int light : {130, 95, 165})
            for (int hue = 0; hue < 360; hue += 10) out.push_back(toRgba(QColor::fromHsl(hue, 200, light)));
        return out;
    }();
    return list;
}

} // namespace

double deltaE(const Rgba& a, const Rgba& b) {
    const auto la = toLab(a), lb = toLab(b);
    return std::sqrt((la[0] - lb[0]) * (la[0] - lb[0]) + (la[1] - lb[1]) * (la[1] - lb[1]) +
                     (la[2] - lb[2]) * (la[2] - lb[2]));
}

int regionColorCandidates() { return int(candidates().size()); }

Rgba distinctRegionColor(const std::vector<Rgba>& existing, std::uint32_t seed, float alpha) {
    const std::vector<Rgba>& list = candidates();
    const std::size_t n = list.size(), start = std::size_t(seed) % n;
    std::size_t best = start;
    double bestDistance = -1.0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = (start + k) % n;
        double nearest = std::numeric_limits<double>::infinity();
        for (const Rgba& e : existing) nearest = std::min(nearest, deltaE(list[i], e));
        if (nearest > bestDistance + 1e-9) {
            bestDistance = nearest;
            best = i;
        }
    }
    Rgba c = list[best];
    c.a = alpha;
    return c;
}

} // namespace mvr::ui
