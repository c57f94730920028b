#include "core/TransferFunction.h"

#include "core/PolygonMath.h"
#include "core/TfDetail.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mvr {

namespace {

bool finite(const glm::dvec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

std::string label(const TfRegion& r) { return r.name.empty() ? std::string("TF region") : "TF region '" + r.name + "'"; }

void requireColor(const std::string& who, const Rgba& c) {
    for (float v : {c.r, c.g, c.b, c.a})
        if (!(std::isfinite(v) && v >= 0.f && v <= 1.f)) {
            std::ostringstream msg;
            msg << who << ": colour channels must be finite and in [0, 1], got " << v;
            throw std::invalid_argument(msg.str());
        }
}

void requireIndex(int i, int count, const char* what) {
    if (i < 0 || i >= count)
        throw std::out_of_range(std::string(what) + ": no region " + std::to_string(i) + " (have " +
                                std::to_string(count) + ")");
}

bool sameGeometry(const TfRegion& a, const TfRegion& b) {
    return a.shape == b.shape && a.rectMin == b.rectMin && a.rectMax == b.rectMax && a.polygon == b.polygon;
}

// Prefixes the region's position so a host can point at the offending list entry.
[[noreturn]] void rethrowAt(int i, const std::invalid_argument& e) {
    throw std::invalid_argument("region " + std::to_string(i) + ": " + e.what());
}

} // namespace

glm::dvec2 TfRegion::boundsMin() const {
    if (shape == RegionShape::Rectangle) return rectMin;
    if (polygon.empty()) return glm::dvec2(0.0);
    glm::dvec2 lo = polygon.front();
    for (const glm::dvec2& v : polygon) lo = glm::dvec2(std::min(lo.x, v.x), std::min(lo.y, v.y));
    return lo;
}

glm::dvec2 TfRegion::boundsMax() const {
    if (shape == RegionShape::Rectangle) return rectMax;
    if (polygon.empty()) return glm::dvec2(0.0);
    glm::dvec2 hi = polygon.front();
    for (const glm::dvec2& v : polygon) hi = glm::dvec2(std::max(hi.x, v.x), std::max(hi.y, v.y));
    return hi;
}

bool TfRegion::contains(const glm::dvec2& p) const {
    if (shape == RegionShape::Rectangle)
        return p.x >= rectMin.x && p.x <= rectMax.x && p.y >= rectMin.y && p.y <= rectMax.y;
    return detail::polygonContains(polygon, p);
}

double TfRegion::gradientFactor(const glm::dvec2& p) const { return detail::RegionGradientEval(*this)(p); }

void TfRegion::validate() const {
    const std::string who = label(*this);
    if (shape == RegionShape::Rectangle) {
        if (!finite(rectMin) || !finite(rectMax))
            throw std::invalid_argument(who + ": rectangle corners must be finite");
        if (!(rectMin.x < rectMax.x && rectMin.y < rectMax.y)) {
            std::ostringstream msg;
            msg << who << ": rectangle needs min < max on both axes (non-zero size), got min (" << rectMin.x << ", "
                << rectMin.y << ") max (" << rectMax.x << ", " << rectMax.y << ")";
            throw std::invalid_argument(msg.str());
        }
    } else if (shape == RegionShape::Polygon) {
        if (polygon.size() < 3)
            throw std::invalid_argument(who + ": polygon needs at least 3 vertices, got " +
                                        std::to_string(polygon.size()));
        for (std::size_t k = 0; k < polygon.size(); ++k)
            if (!finite(polygon[k]))
                throw std::invalid_argument(who + ": polygon vertex " + std::to_string(k) + " is not finite");
        if (!detail::polygonHasArea(polygon))
            throw std::invalid_argument(who + ": polygon encloses no area (collinear or self-cancelling outline)");
    } else {
        throw std::invalid_argument(who + ": unknown shape");
    }
    requireColor(who, color);
    try {
        gradient.validate();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(who + ": " + e.what());
    }
}

int TransferFunction::addRegion(TfRegion r) {
    const int index = regionCount();
    if (index >= kMaxRegions)
        throw std::invalid_argument("transfer function: at most " + std::to_string(kMaxRegions) +
                                    " regions (8-bit material ids)");
    try {
        r.validate();
    } catch (const std::invalid_argument& e) {
        rethrowAt(index, e);
    }
    // Grow a copy of the matrix first so an allocation failure leaves both lists untouched.
    MaterialTransitionTable table = table_;
    table.addMaterial();
    regions_.push_back(std::move(r));
    table_ = std::move(table);
    colorRevision_ = materialRevision_ = transitionRevision_ = nextRevision();
    return index;
}

void TransferFunction::linkNewRegionCells(int i) {
    requireIndex(i, regionCount(), "linkNewRegionCells");
    const int m = i + 1;
    const auto cell = [](const Rgba& c, float a) { return Rgba{c.r, c.g, c.b, a}; };
    MaterialTransitionTable table = table_;
    const Rgba own = regions_[std::size_t(i)].color;
    table.set(m, m, cell(own, kNewInteriorAlpha));
    table.set(0, m, cell(own, kNewSurfaceAlpha));
    table.set(m, 0, cell(own, kNewExitAlpha));
    for (int j = 1; j < table.order(); ++j) {
        if (j == m) continue;
        table.set(j, m, cell(own, kNewInterfaceAlpha));
        table.set(m, j, cell(regions_[std::size_t(j - 1)].color, kNewInterfaceAlpha));
    }
    if (table == table_) return;
    table_ = std::move(table);
    transitionRevision_ = nextRevision();
}

void TransferFunction::setRegion(int i, TfRegion r) {
    requireIndex(i, regionCount(), "setRegion");
    try {
        r.validate();
    } catch (const std::invalid_argument& e) {
        rethrowAt(i, e);
    }
    TfRegion& old = regions_[std::size_t(i)];
    bool geometry = !sameGeometry(old, r);
    const bool shown = old.hidden != r.hidden;
    geometry = geometry || shown; // a shown/hidden change classifies differently, like a move
    const bool look = geometry || !(old.color == r.color) || !(old.gradient == r.gradient);
    if (!(old.color == r.color) && relinkCells(i + 1, r.color)) transitionRevision_ = nextRevision();
    old = std::move(r);
    if (look) colorRevision_ = nextRevision();
    if (geometry) materialRevision_ = nextRevision();
}

void TransferFunction::setRegionColor(int i, const Rgba& c) {
    requireIndex(i, regionCount(), "setRegionColor");
    TfRegion& r = regions_[std::size_t(i)];
    try {
        requireColor(label(r), c);
    } catch (const std::invalid_argument& e) {
        rethrowAt(i, e);
    }
    if (r.color == c) return;
    if (relinkCells(i + 1, c)) transitionRevision_ = nextRevision();
    r.color = c;
    colorRevision_ = nextRevision();
}

bool TransferFunction::relinkCells(int id, const Rgba& newColor) {
    bool changed = false;
    for (int from = 0; from < table_.order(); ++from)
        for (int to = 0; to < table_.order(); ++to) {
            const Rgba old = table_.at(from, to);
            if (linkSource(from, to) != id || old == MaterialTransitionTable::kDefaultCell || transitionIsCustom(from, to))
                continue;
            const Rgba now{newColor.r, newColor.g, newColor.b, old.a};
            if (now == old) continue;
            table_.set(from, to, now);
            changed = true;
        }
    return changed;
}

Rgba TransferFunction::linkedTransition(int from, int to, float alpha) const {
    (void)table_.at(from, to); // bounds
    const int source = linkSource(from, to);
    const Rgba c = source > 0 ? regions_[std::size_t(source - 1)].color : MaterialTransitionTable::kDefaultCell;
    return Rgba{c.r, c.g, c.b, alpha};
}

bool TransferFunction::transitionIsCustom(int from, int to) const {
    const Rgba& c = table_.at(from, to);
    if (linkSource(from, to) == 0 || c == MaterialTransitionTable::kDefaultCell) return false; // never set
    const Rgba l = linkedTransition(from, to, c.a);
    // Within half a step of 8 bits: a colour read back from JSON or a picker is still linked.
    constexpr float tol = 0.5f / 255.f;
    return std::abs(c.r - l.r) > tol || std::abs(c.g - l.g) > tol || std::abs(c.b - l.b) > tol;
}

void TransferFunction::resetTransition(int from, int to) {
    if (linkSource(from, to) == 0) return;
    setTransition(from, to, linkedTransition(from, to, table_.at(from, to).a));
}

void TransferFunction::setRegionGradient(int i, const AlphaGradient& g) {
    requireIndex(i, regionCount(), "setRegionGradient");
    TfRegion& r = regions_[std::size_t(i)];
    try {
        g.validate();
    } catch (const std::invalid_argument& e) {
        rethrowAt(i, e);
    }
    if (r.gradient == g) return;
    r.gradient = g;
    colorRevision_ = nextRevision();
}

void TransferFunction::removeRegion(int i) {
    requireIndex(i, regionCount(), "removeRegion");
    MaterialTransitionTable table = table_;
    table.removeMaterial(i + 1);
    regions_.erase(regions_.begin() + i);
    table_ = std::move(table);
    colorRevision_ = materialRevision_ = transitionRevision_ = nextRevision();
}

void TransferFunction::setRegionHidden(int i, bool hidden) {
    requireIndex(i, regionCount(), "setRegionHidden");
    TfRegion& r = regions_[std::size_t(i)];
    if (r.hidden == hidden) return;
    r.hidden = hidden;
    colorRevision_ = materialRevision_ = nextRevision();
}

void TransferFunction::moveRegion(int from, int to) {
    requireIndex(from, regionCount(), "moveRegion");
    requireIndex(to, regionCount(), "moveRegion");
    if (from == to) return;
    // Position k of the new list holds old region order[k]; matrix index 0 (air) stays.
    std::vector<int> order(regions_.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = int(k);
    const int moved = order[std::size_t(from)];
    order.erase(order.begin() + from);
    order.insert(order.begin() + to, moved);
    const auto oldId = [&order](int m) { return m == 0 ? 0 : order[std::size_t(m - 1)] + 1; };
    MaterialTransitionTable table(regionCount());
    for (int a = 0; a < table.order(); ++a)
        for (int b = 0; b < table.order(); ++b) table.set(a, b, table_.at(oldId(a), oldId(b)));
    std::vector<TfRegion> regions;
    regions.reserve(regions_.size());
    for (int k : order) regions.push_back(regions_[std::size_t(k)]);
    regions_ = std::move(regions);
    table_ = std::move(table);
    colorRevision_ = materialRevision_ = transitionRevision_ = nextRevision();
}

void TransferFunction::setGlobalAlpha(const GlobalAlpha& g) {
    if (!(std::isfinite(g.value) && g.value >= 0.f && g.value <= 1.f)) {
        std::ostringstream msg;
        msg << "global alpha: value must be finite and in [0, 1], got " << g.value;
        throw std::invalid_argument(msg.str());
    }
    if (globalAlpha_ == g) return;
    globalAlpha_ = g;
    colorRevision_ = nextRevision();
}

void TransferFunction::setTransition(int from, int to, const Rgba& c) {
    if (table_.at(from, to) == c) return; // at() also bounds-checks
    table_.set(from, to, c);
    transitionRevision_ = nextRevision();
}

void TransferFunction::setTransitions(const MaterialTransitionTable& t) {
    if (t.order() != regionCount() + 1)
        throw std::invalid_argument("transitions: table must be " + std::to_string(regionCount() + 1) + "x" +
                                    std::to_string(regionCount() + 1) + " (regions + air), got " +
                                    std::to_string(t.order()) + "x" + std::to_string(t.order()));
    if (table_ == t) return;
    table_ = t;
    transitionRevision_ = nextRevision();
}

float TransferFunction::regionAlphaAt(int i, const glm::dvec2& p) const {
    requireIndex(i, regionCount(), "regionAlphaAt");
    const TfRegion& r = regions_[std::size_t(i)];
    return detail::regionAlpha(r, globalAlpha_, detail::RegionGradientEval(r)(p));
}

int TransferFunction::materialAt(const glm::dvec2& p) const {
    for (int i = regionCount() - 1; i >= 0; --i)
        if (!regions_[std::size_t(i)].hidden && regions_[std::size_t(i)].contains(p)) return i + 1;
    return 0;
}

Rgba TransferFunction::colorAt(const glm::dvec2& p) const {
    Rgba out{};
    for (const TfRegion& r : regions_) {
        if (r.hidden || !r.contains(p)) continue;
        const float a = detail::regionAlpha(r, globalAlpha_, detail::RegionGradientEval(r)(p));
        out = detail::sourceOver({r.color.r, r.color.g, r.color.b, a}, out);
    }
    return out;
}

} // namespace mvr
