// The classic marching-cubes tables (core/MarchingCubesTables): a few known entries, the edge
// table derived from the triangle table, and the topology every case must have (each triangle
// edge is a crossed cube edge, every crossed edge is used, the surface is closed inside the cube).
#include "core/MarchingCubesTables.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

namespace mvr::mc {
namespace {

TEST(MarchingCubesTables, KnownEntries) {
    EXPECT_EQ(kEdgeTable[0], 0x000);
    EXPECT_EQ(kEdgeTable[1], 0x109);
    EXPECT_EQ(kEdgeTable[3], 0x30a);
    EXPECT_EQ(kEdgeTable[255], 0x000);
    EXPECT_EQ(kEdgeTable[254], 0x109);
    EXPECT_EQ(kEdgeTable[0x55], 0x0ff);
    const std::array<std::int8_t, 16> row1 = {0, 8, 3, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
    EXPECT_EQ(kTriTable[1], row1);
    const std::array<std::int8_t, 16> row3 = {1, 8, 3, 9, 8, 1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
    EXPECT_EQ(kTriTable[3], row3);
    const std::array<std::int8_t, 16> row254 = {0, 3, 8, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
    EXPECT_EQ(kTriTable[254], row254);
    EXPECT_EQ(triangleCount(0), 0);
    EXPECT_EQ(triangleCount(255), 0);
    EXPECT_EQ(triangleCount(1), 1);
    EXPECT_EQ(triangleCount(0x0f), 2);
    int total = 0, maxCount = 0;
    for (int c = 0; c < 256; ++c) {
        total += triangleCount(c);
        maxCount = std::max(maxCount, triangleCount(c));
    }
    EXPECT_EQ(total, 820);
    EXPECT_EQ(maxCount, 5);
}

TEST(MarchingCubesTables, TrianglesUseExactlyTheEdgesTheEdgeTableMarks) {
    for (int c = 0; c < 256; ++c) {
        SCOPED_TRACE("case " + std::to_string(c));
        const auto& row = kTriTable[std::size_t(c)];
        std::uint16_t used = 0;
        int k = 0;
        for (; k < 16 && row[std::size_t(k)] >= 0; ++k) {
            ASSERT_LT(row[std::size_t(k)], 12);
            used = std::uint16_t(used | (1u << row[std::size_t(k)]));
        }
        EXPECT_EQ(k % 3, 0);
        for (; k < 16; ++k) EXPECT_EQ(row[std::size_t(k)], -1) << "padding";
        EXPECT_EQ(used, kEdgeTable[std::size_t(c)]);
        // An edge is crossed iff its corners differ in the case bits.
        for (int e = 0; e < 12; ++e) {
            const int a = kEdgeCorners[std::size_t(e)][0], b = kEdgeCorners[std::size_t(e)][1];
            const bool crossed = ((c >> a) & 1) != ((c >> b) & 1);
            EXPECT_EQ(bool(kEdgeTable[std::size_t(c)] & (1u << e)), crossed) << "edge " << e;
        }
        EXPECT_EQ(kEdgeTable[std::size_t(c)], kEdgeTable[std::size_t(255 - c)]) << "complement symmetry";
    }
}

TEST(MarchingCubesTables, SurfacesAreClosedInsideTheCube) {
    // With vertices at edge midpoints, a segment between two vertices lies on a cube face iff both
    // edges share that face; such segments bound the surface once, every other segment is shared by
    // exactly two triangles.
    auto mid2 = [](int e) { // twice the midpoint, integer coordinates in {0,1,2}
        const auto& c0 = kCornerOffsets[std::size_t(kEdgeCorners[std::size_t(e)][0])];
        const auto& c1 = kCornerOffsets[std::size_t(kEdgeCorners[std::size_t(e)][1])];
        return std::array<int, 3>{c0[0] + c1[0], c0[1] + c1[1], c0[2] + c1[2]};
    };
    for (int c = 0; c < 256; ++c) {
        SCOPED_TRACE("case " + std::to_string(c));
        std::map<std::pair<int, int>, int> segments;
        const auto& row = kTriTable[std::size_t(c)];
        for (int t = 0; t < 5 && row[std::size_t(3 * t)] >= 0; ++t)
            for (int k = 0; k < 3; ++k) {
                const int a = row[std::size_t(3 * t + k)], b = row[std::size_t(3 * t + (k + 1) % 3)];
                ASSERT_NE(a, b);
                ++segments[{std::min(a, b), std::max(a, b)}];
            }
        for (const auto& [seg, n] : segments) {
            const auto p = mid2(seg.first), q = mid2(seg.second);
            bool onFace = false;
            for (int i = 0; i < 3; ++i) onFace = onFace || (p[std::size_t(i)] == q[std::size_t(i)] && p[std::size_t(i)] != 1);
            EXPECT_EQ(n, onFace ? 1 : 2) << "segment " << seg.first << "-" << seg.second;
        }
    }
}

} // namespace
} // namespace mvr::mc
