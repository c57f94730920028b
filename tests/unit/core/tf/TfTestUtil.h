#pragma once
// Small builders shared by the TF unit tests.
#include "core/TransferFunction.h"

#include <glm/vec2.hpp>

#include <string>
#include <vector>

namespace mvr::tftest {

inline TfRegion rect(glm::dvec2 lo, glm::dvec2 hi, Rgba color = {1.f, 1.f, 1.f, 1.f}, std::string name = {}) {
    TfRegion r;
    r.name = std::move(name);
    r.shape = RegionShape::Rectangle;
    r.rectMin = lo;
    r.rectMax = hi;
    r.color = color;
    return r;
}

inline TfRegion lasso(std::vector<glm::dvec2> pts, Rgba color = {1.f, 1.f, 1.f, 1.f}, std::string name = {}) {
    TfRegion r;
    r.name = std::move(name);
    r.shape = RegionShape::Polygon;
    r.polygon = std::move(pts);
    r.color = color;
    return r;
}

inline double centre(int i, int size) { return (double(i) + 0.5) / double(size); }

// Shapes with hand-known interiors (see the tests for the expected texels).
inline std::vector<glm::dvec2> triangle09() { return {{0.0, 0.0}, {0.9, 0.0}, {0.0, 0.9}}; }
// An "L": the unit square without its top-right quarter (concave at (0.5, 0.5)).
inline std::vector<glm::dvec2> lShape() {
    return {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.5}, {0.5, 0.5}, {0.5, 1.0}, {0.0, 1.0}};
}
// Self-intersecting at (0.5, 0.5): the left and right wedges are inside, top and bottom are not.
inline std::vector<glm::dvec2> bowTie() { return {{0.0, 0.0}, {1.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}}; }
// The same bow-tie turned upright (an hourglass): its two diagonals cross at y = ½, halfway
// between its only two vertex heights, where its even-odd width is exactly zero.
inline std::vector<glm::dvec2> hourglass() { return {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}}; }
// Five-pointed star drawn in one stroke: the pentagon in the middle has winding number 2, so it
// is outside under even-odd (a non-zero fill would include it).
inline std::vector<glm::dvec2> pentagram() {
    return {{0.5, 1.0}, {0.2, 0.0}, {1.0, 0.62}, {0.0, 0.62}, {0.8, 0.0}};
}

} // namespace mvr::tftest
