#include "core/PolygonMath.h"

#include <algorithm>
#include <cstddef>

namespace mvr::detail {

bool polygonContains(const std::vector<glm::dvec2>& poly, const glm::dvec2& p) {
    bool inside = false;
    const std::size_t n = poly.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const glm::dvec2& a = poly[j];
        const glm::dvec2& b = poly[i];
        if (edgeCrossesRow(a, b, p.y) && p.x < edgeCrossX(a, b, p.y)) inside = !inside;
    }
    return inside;
}

void polygonRowCrossings(const std::vector<glm::dvec2>& poly, double y, std::vector<double>& xs) {
    xs.clear();
    const std::size_t n = poly.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const glm::dvec2& a = poly[j];
        const glm::dvec2& b = poly[i];
        if (edgeCrossesRow(a, b, y)) xs.push_back(edgeCrossX(a, b, y));
    }
    std::sort(xs.begin(), xs.end());
}

namespace {

// An edge with its lower end first, so an edge and its reverse evaluate to identical x values
// (a doubled edge must cancel exactly, not leave a rounding-sized sliver).
struct Edge {
    glm::dvec2 lo, hi;
    double xAt(double y) const { return lo.x + (y - lo.y) * (hi.x - lo.x) / (hi.y - lo.y); }
};

} // namespace

bool polygonHasArea(const std::vector<glm::dvec2>& poly) {
    if (poly.size() < 3) return false;
    std::vector<Edge> edges;
    std::vector<double> ys;
    double minX = poly[0].x, maxX = poly[0].x;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const glm::dvec2& a = poly[j];
        const glm::dvec2& b = poly[i];
        minX = std::min(minX, b.x);
        maxX = std::max(maxX, b.x);
        ys.push_back(b.y);
        if (a.y < b.y) edges.push_back({a, b});
        else if (b.y < a.y) edges.push_back({b, a});
        // horizontal edges bound no area of their own
    }
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    const double tolerance = 1e-12 * (maxX - minX);

    // Between consecutive vertex heights the outline is a set of full-height segments; between
    // their mutual crossings the even-odd width is linear in y, so one midpoint per piece decides
    // whether that piece has area. Most lassos answer on the first slab.
    std::vector<const Edge*> active;
    std::vector<double> cuts, xs;
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
        const double ya = ys[k], yb = ys[k + 1];
        active.clear();
        for (const Edge& e : edges)
            if (e.lo.y <= ya && e.hi.y >= yb) active.push_back(&e);
        if (active.size() < 2) continue;
        cuts.assign({ya, yb});
        for (std::size_t i = 0; i < active.size(); ++i)
            for (std::size_t j = i + 1; j < active.size(); ++j) {
                const double da = active[i]->xAt(ya) - active[j]->xAt(ya);
                const double db = active[i]->xAt(yb) - active[j]->xAt(yb);
                if ((da < 0 && db > 0) || (da > 0 && db < 0)) cuts.push_back(ya + (yb - ya) * da / (da - db));
            }
        std::sort(cuts.begin(), cuts.end());
        for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
            if (!(cuts[c + 1] > cuts[c])) continue;
            const double ym = 0.5 * (cuts[c] + cuts[c + 1]);
            xs.clear();
            for (const Edge* e : active) xs.push_back(e->xAt(ym));
            std::sort(xs.begin(), xs.end());
            double width = 0.0;
            for (std::size_t i = 0; i + 1 < xs.size(); i += 2) width += xs[i + 1] - xs[i];
            if (width > tolerance) return true;
        }
    }
    return false;
}

} // namespace mvr::detail
