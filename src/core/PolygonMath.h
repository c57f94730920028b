#pragma once
// Private helpers of the TF model (not part of the public API): even-odd lasso geometry.
// The point test and the scanline crossings used by the rasteriser share one crossing formula,
// so a texel is filled exactly when TfRegion::contains() says its centre is inside.
#include <glm/vec2.hpp>

#include <vector>

namespace mvr::detail {

// Half-open rule: an edge counts for a horizontal line at y when exactly one end lies above y.
// This makes every closed loop cross a line an even number of times, also through vertices.
inline bool edgeCrossesRow(const glm::dvec2& a, const glm::dvec2& b, double y) {
    return (a.y > y) != (b.y > y);
}

// x where edge a→b meets the line at y (only meaningful when edgeCrossesRow).
inline double edgeCrossX(const glm::dvec2& a, const glm::dvec2& b, double y) {
    return a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
}

// Even-odd rule: inside when an odd number of crossings lie strictly right of p.
bool polygonContains(const std::vector<glm::dvec2>& poly, const glm::dvec2& p);

// Crossings of the polygon outline with the line at y, sorted ascending. Under the even-odd rule
// a point on that line is inside exactly when it lies in [xs[2k], xs[2k+1]) for some k.
void polygonRowCrossings(const std::vector<glm::dvec2>& poly, double y, std::vector<double>& xs);

// True when the even-odd interior has non-zero area. The signed (shoelace) area cannot decide
// this: a symmetric bow-tie sums to 0 yet has area, a triangle traced twice sums to 2A yet has none.
bool polygonHasArea(const std::vector<glm::dvec2>& poly);

} // namespace mvr::detail
