#include "core/TfTextures.h"

#include "core/PolygonMath.h"
#include "core/TfDetail.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mvr {

namespace {

constexpr int kMaxRasterSize = 16384;

void requireSize(int size, const char* what) {
    if (size < 1 || size > kMaxRasterSize)
        throw std::invalid_argument(std::string(what) + ": texture size must be in [1, " +
                                    std::to_string(kMaxRasterSize) + "], got " + std::to_string(size));
}

using detail::texelCentre;

// Smallest i in [0, S] whose centre is ≥ v (S when none). The estimate is corrected against the
// exact centre expression so span ends agree with TfRegion::contains() at every centre.
int firstCentreAtLeast(double v, int size) {
    if (!(v > texelCentre(0, size))) return 0;
    if (v > texelCentre(size - 1, size)) return size;
    int i = int(std::clamp(std::ceil(v * size - 0.5), 0.0, double(size - 1)));
    while (i > 0 && texelCentre(i - 1, size) >= v) --i;
    while (i < size && texelCentre(i, size) < v) ++i;
    return i;
}

// Smallest i in [0, S] whose centre is > v (S when none): the exclusive end of "centre ≤ v".
int firstCentreAbove(double v, int size) {
    if (!(v >= texelCentre(0, size))) return 0; // NaN included: an empty span, never a cast of NaN
    if (v >= texelCentre(size - 1, size)) return size;
    int i = int(std::clamp(std::floor(v * size - 0.5), 0.0, double(size - 1)));
    while (i > 0 && texelCentre(i - 1, size) > v) --i;
    while (i < size && texelCentre(i, size) <= v) ++i;
    return i;
}

// Calls span(row, x0, x1) for every run of texels [x0, x1) of row `row` whose centres the region
// contains, visiting only the rows and columns of its bounding box. Polygons are filled by
// scanline crossings (O(vertices) per row) rather than a point test per texel.
template <class Span>
void forEachSpan(const TfRegion& region, int size, std::vector<double>& xs, Span&& span) {
    const glm::dvec2 lo = region.boundsMin(), hi = region.boundsMax();
    const int r0 = firstCentreAtLeast(lo.y, size), r1 = firstCentreAbove(hi.y, size);
    if (region.shape == RegionShape::Rectangle) {
        const int x0 = firstCentreAtLeast(lo.x, size), x1 = firstCentreAbove(hi.x, size);
        if (x0 >= x1) return;
        for (int r = r0; r < r1; ++r) span(r, x0, x1);
        return;
    }
    for (int r = r0; r < r1; ++r) {
        detail::polygonRowCrossings(region.polygon, texelCentre(r, size), xs);
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
            const int x0 = firstCentreAtLeast(xs[k], size), x1 = firstCentreAtLeast(xs[k + 1], size);
            if (x0 < x1) span(r, x0, x1);
        }
    }
}

} // namespace

ColorTfImage rasterizeColorTf(const TransferFunction& tf, int size) {
    requireSize(size, "colour TF");
    ColorTfImage img;
    img.size = size;
    img.texels.assign(std::size_t(size) * std::size_t(size), Rgba{}); // transparent, never left unset
    std::vector<double> xs;
    for (const TfRegion& region : tf.regions()) {
        if (region.hidden) continue; // classifies nothing (TfRegion::hidden)
        const detail::RegionGradientEval gradient(region);
        forEachSpan(region, size, xs, [&](int r, int x0, int x1) {
            const double y = texelCentre(r, size);
            Rgba* row = img.texels.data() + std::size_t(r) * std::size_t(size);
            for (int x = x0; x < x1; ++x) {
                const glm::dvec2 p(texelCentre(x, size), y);
                const float a = detail::regionAlpha(region, tf.globalAlpha(), gradient(p));
                row[x] = detail::sourceOver({region.color.r, region.color.g, region.color.b, a}, row[x]);
            }
        });
    }
    return img;
}

MaterialIdImage rasterizeMaterialIds(const TransferFunction& tf, int size) {
    requireSize(size, "material ids");
    MaterialIdImage img;
    img.size = size;
    img.texels.assign(std::size_t(size) * std::size_t(size), std::uint8_t(0)); // air
    std::vector<double> xs;
    const int n = tf.regionCount();
    for (int i = 0; i < n; ++i) {
        // Painting in list order lets later regions overwrite earlier ones, as materialAt() decides.
        const auto id = std::uint8_t(i + 1);
        if (tf.region(i).hidden) continue; // classifies nothing (TfRegion::hidden)
        forEachSpan(tf.region(i), size, xs, [&](int r, int x0, int x1) {
            std::uint8_t* row = img.texels.data() + std::size_t(r) * std::size_t(size);
            std::fill(row + x0, row + x1, id);
        });
    }
    return img;
}

TransitionImage rasterizeTransitions(const TransferFunction& tf) {
    TransitionImage img; // every texel transparent black until a table cell lands on it
    const MaterialTransitionTable& t = tf.transitions();
    const int n = std::min(t.order(), TransitionImage::kSize);
    for (int from = 0; from < n; ++from)
        for (int to = 0; to < n; ++to)
            img.texels[std::size_t(from) * TransitionImage::kSize + std::size_t(to)] = t.at(from, to);
    return img;
}

int texelIndex(double u, int size) {
    if (size < 1) throw std::invalid_argument("texelIndex: size must be at least 1, got " + std::to_string(size));
    if (!(u > 0.0)) return 0; // also NaN: a defined texel rather than an undefined conversion
    const double f = std::floor(u * double(size));
    return f >= double(size) ? size - 1 : int(f);
}

glm::dvec4 sampleColorTfBilinear(const ColorTfImage& tf, double u, double v) {
    const int n = tf.size;
    const double x = u * n - 0.5, y = v * n - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const int x0 = std::clamp(int(fx), 0, n - 1), x1 = std::clamp(int(fx) + 1, 0, n - 1);
    const int y0 = std::clamp(int(fy), 0, n - 1), y1 = std::clamp(int(fy) + 1, 0, n - 1);
    // Premultiplied, then divided by the filtered alpha (as the shaders' lookupColorTf).
    auto t = [&](int xx, int yy) {
        const Rgba& c = tf.at(xx, yy);
        return glm::dvec4(double(c.r) * c.a, double(c.g) * c.a, double(c.b) * c.a, c.a);
    };
    const glm::dvec4 p =
        (1 - ay) * ((1 - ax) * t(x0, y0) + ax * t(x1, y0)) + ay * ((1 - ax) * t(x0, y1) + ax * t(x1, y1));
    return p.a > 0.0 ? glm::dvec4(p.r / p.a, p.g / p.a, p.b / p.a, p.a) : glm::dvec4(0.0);
}

} // namespace mvr
