#pragma once
// The classic marching-cubes tables (Lorensen & Cline 1987, in the public-domain form published
// by Paul Bourke, "Polygonising a scalar field", tables by Cory Gene Bloyd), used by the
// `material-mc` mode (docs/decisions.md K5). Cube corner order and edge numbering:
//   corners v0 (0,0,0) v1 (1,0,0) v2 (1,1,0) v3 (0,1,0) v4 (0,0,1) v5 (1,0,1) v6 (1,1,1) v7 (0,1,1);
//   edges 0..3 = bottom ring v0v1 v1v2 v2v3 v3v0, 4..7 = top ring v4v5 v5v6 v6v7 v7v4,
//   8..11 = verticals v0v4 v1v5 v2v6 v3v7.
// Case index bit i is set when corner i is "inside" (for the material modes: its material differs
// from the ray's current material).
#include <array>
#include <cstdint>

namespace mvr::mc {

inline constexpr std::array<std::array<int, 3>, 8> kCornerOffsets = {
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
inline constexpr std::array<std::array<int, 2>, 12> kEdgeCorners = {
    {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

// 12-bit masks of the edges a case's surface crosses.
extern const std::array<std::uint16_t, 256> kEdgeTable;
// Up to five triangles per case as edge indices, terminated (and padded) by -1.
extern const std::array<std::array<std::int8_t, 16>, 256> kTriTable;

// Number of triangles of a case (0..5).
int triangleCount(int cubeIndex);

} // namespace mvr::mc
