#pragma once
// The transfer function painted on the embedding: regions in normalised embedding coordinates
// [0,1]² (y up), each with a colour, an optional alpha gradient and a material (its 1-based
// position in the list), a global alpha override, and the material-transition matrix.
#include "core/AlphaGradient.h"
#include "core/Color.h"
#include "core/MaterialTransitionTable.h"
#include "core/Revision.h"

#include <glm/vec2.hpp>

#include <string>
#include <vector>

namespace mvr {

enum class RegionShape { Rectangle, Polygon };

struct TfRegion {
    std::string name;
    RegionShape shape = RegionShape::Rectangle;
    // Rectangle: min corner and max corner. Polygon: the lasso vertices (≥ 3), closed implicitly;
    // inside = even-odd rule. Both in normalised embedding coordinates.
    glm::dvec2 rectMin{0.0}, rectMax{0.0};
    std::vector<glm::dvec2> polygon;
    Rgba color{122.f / 255.f, 122.f / 255.f, 1.f, 50.f / 255.f};
    AlphaGradient gradient;
    // A hidden region classifies nothing: colorAt, materialAt and the rasterised tables skip it
    // (its voxels fall to the regions below it, or to air), it keeps its place and material id.
    bool hidden = false;

    // Axis-aligned bounds (the rectangle itself, or the polygon's bounding box).
    glm::dvec2 boundsMin() const;
    glm::dvec2 boundsMax() const;
    bool contains(const glm::dvec2& p) const;
    // Region alpha multiplier from the gradient at p (1 without a gradient).
    double gradientFactor(const glm::dvec2& p) const;
    // Throws std::invalid_argument for a degenerate or non-finite shape (rectangle with min > max
    // or zero size, polygon with < 3 vertices or no even-odd area), a colour channel outside [0,1]
    // or an out-of-range gradient parameter.
    void validate() const;
    bool operator==(const TfRegion&) const = default;
};

struct GlobalAlpha {
    bool enabled = false;
    float value = 100.f / 255.f; // replaces every region's own alpha when enabled (gradients still apply)
    bool operator==(const GlobalAlpha&) const = default;
};

class TransferFunction {
public:
    static constexpr int kMaxRegions = MaterialTransitionTable::kMaxMaterials;

    const std::vector<TfRegion>& regions() const { return regions_; }
    int regionCount() const { return int(regions_.size()); }
    const TfRegion& region(int i) const { return regions_.at(std::size_t(i)); }

    // Adds a region (material id = new count) and a transparent row/column in the matrix (an
    // editor then calls linkNewRegionCells for visible defaults).
    // Throws std::invalid_argument for a degenerate shape or past kMaxRegions.
    // Returns the new region's index (its material id is index + 1).
    int addRegion(TfRegion r);
    // Replaces the geometry/colour/gradient of region i (its material stays i+1).
    // Index errors throw std::out_of_range, invalid regions/colours/gradients std::invalid_argument;
    // a failed call changes nothing. Setting an equal value keeps the revisions.
    void setRegion(int i, TfRegion r);
    void setRegionColor(int i, const Rgba& c);
    void setRegionGradient(int i, const AlphaGradient& g);
    // Shows or hides region i (TfRegion::hidden); std::out_of_range for a bad index.
    void setRegionHidden(int i, bool hidden);
    // Moves region `from` to position `to` (both 0-based, std::out_of_range outside the list):
    // later regions win where regions overlap, so this changes what overlaps show. Material ids
    // follow the positions and the matrix's rows and columns move with their regions.
    void moveRegion(int from, int to);
    // Removes region i: material ids of later regions shift down, matrix re-indexed (docs/decisions.md D5).
    void removeRegion(int i);

    const GlobalAlpha& globalAlpha() const { return globalAlpha_; }
    void setGlobalAlpha(const GlobalAlpha& g);

    const MaterialTransitionTable& transitions() const { return table_; }
    // Linked cells: a cell's colour (rgb) comes from a region — the one entered (`to`), or the one
    // left for air (`from` when `to` is air); air → air has none. A cell whose rgb is that region's
    // follows it: a region colour change rewrites its rgb and keeps its alpha (the opacity of an
    // interface is its own). A cell of another rgb (set by setTransition or loaded) is custom and
    // is left alone; one still at MaterialTransitionTable::kDefaultCell (never set) is neither: it
    // is not marked and not rewritten. Nothing extra is stored: the scene JSON is unchanged.
    bool transitionIsCustom(int from, int to) const;
    // The rgb a linked cell has now (with `alpha`); air → air gives kDefaultCell's rgb.
    Rgba linkedTransition(int from, int to, float alpha) const;
    // Default alphas of a new region's cells: interior, air → region, region → region, region → air.
    static constexpr float kNewInteriorAlpha = 0.04f, kNewSurfaceAlpha = 0.8f, kNewInterfaceAlpha = 0.5f,
                           kNewExitAlpha = 0.f;
    void setTransition(int from, int to, const Rgba& c);
    // Gives region i's row and column (a region just drawn in an editor) visible linked cells:
    // surface from air kNewSurfaceAlpha, interfaces kNewInterfaceAlpha, interior kNewInteriorAlpha,
    // to air kNewExitAlpha.
    void linkNewRegionCells(int i);
    // Makes a custom cell follow its region again (its alpha stays).
    void resetTransition(int from, int to);
    // Replaces the whole matrix; its order must be regionCount()+1 (std::invalid_argument).
    void setTransitions(const MaterialTransitionTable& t);

    // Effective alpha of region i at p (global alpha override and gradient applied).
    float regionAlphaAt(int i, const glm::dvec2& p) const;
    // Material at normalised position p: 1 + index of the last shown region containing p, 0 = air.
    int materialAt(const glm::dvec2& p) const;
    // Colour at p: every shown region containing p composited SourceOver in list order (straight alpha).
    Rgba colorAt(const glm::dvec2& p) const;

    // Revisions of the three derived tables, so a renderer re-uploads only what changed.
    Revision colorRevision() const { return colorRevision_; }
    Revision materialRevision() const { return materialRevision_; }
    Revision transitionRevision() const { return transitionRevision_; }

    bool operator==(const TransferFunction& o) const {
        return regions_ == o.regions_ && globalAlpha_ == o.globalAlpha_ && table_ == o.table_;
    }

private:
    // The region whose colour linked cell (from, to) takes: 0 = none (air → air).
    static int linkSource(int from, int to) { return to > 0 ? to : from; }
    // Rewrites the rgb of the linked cells of material `id` for its colour `newColor` (the region
    // still has its old colour); returns whether a cell changed.
    bool relinkCells(int id, const Rgba& newColor);
    std::vector<TfRegion> regions_;
    GlobalAlpha globalAlpha_;
    MaterialTransitionTable table_;
    Revision colorRevision_ = nextRevision();
    Revision materialRevision_ = nextRevision();
    Revision transitionRevision_ = nextRevision();
};

} // namespace mvr
