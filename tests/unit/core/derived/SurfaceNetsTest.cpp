// core/derived/SurfaceNets: the extraction of material-surfacenets against hand-computed answers —
// a single voxel, two touching voxels of different materials, a plane, a three-material corner,
// the volume boundary, the smoothing constraint and the size checks.
#include "core/Error.h"
#include "core/derived/SurfaceNets.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

namespace mvr {
namespace {

std::vector<std::uint8_t> labels(VolumeSize s, const std::function<int(int, int, int)>& f) {
    std::vector<std::uint8_t> l(std::size_t(s.x) * s.y * s.z);
    for (int z = 0; z < s.z; ++z)
        for (int y = 0; y < s.y; ++y)
            for (int x = 0; x < s.x; ++x) l[std::size_t(x + s.x * (y + s.y * z))] = std::uint8_t(f(x, y, z));
    return l;
}

void forEachCube(const SurfaceNet& net, const std::function<void(const glm::ivec3&)>& f) {
    for (int z = -1; z < net.volume.z; ++z)
        for (int y = -1; y < net.volume.y; ++y)
            for (int x = -1; x < net.volume.x; ++x) f({x, y, z});
}

int bits(int p) {
    int n = 0;
    for (; p; p &= p - 1) ++n;
    return n;
}

void expectNear(const glm::vec3& a, const glm::dvec3& b, double eps, const std::string& what) {
    EXPECT_NEAR(a.x, b.x, eps) << what;
    EXPECT_NEAR(a.y, b.y, eps) << what;
    EXPECT_NEAR(a.z, b.z, eps) << what;
}

TEST(SurfaceNets, SingleVoxelGivesEightVerticesAroundItsCentre) {
    const VolumeSize s{3, 3, 3};
    const auto ids = labels(s, [](int x, int y, int z) { return x == 1 && y == 1 && z == 1 ? 1 : 0; });
    const SurfaceNet net = extractSurfaceNet(ids, s, 0);
    EXPECT_EQ(net.cells, glm::ivec3(4, 4, 4));
    EXPECT_EQ(net.surfaceCubes, 8);
    forEachCube(net, [&](const glm::ivec3& c) {
        const bool around = glm::all(glm::greaterThanEqual(c, glm::ivec3(0))) &&
                            glm::all(glm::lessThanEqual(c, glm::ivec3(1)));
        if (!around) {
            EXPECT_EQ(net.pattern(c), 0);
            return;
        }
        // Three crossed edges (to the three neighbours inside the cube), mean of their midpoints:
        // 1.5 ∓ 1/6 per axis; the normal points to the voxel (material 1 > air).
        EXPECT_EQ(bits(net.pattern(c)), 3);
        const glm::dvec3 expected = glm::dvec3(1.5) + (glm::dvec3(c) - 0.5) / 3.0;
        expectNear(net.vertex(c), expected, 1e-6, "vertex");
        const glm::dvec3 toCentre = glm::normalize(glm::dvec3(1.5) - expected);
        EXPECT_GT(glm::dot(glm::dvec3(net.normal(c)), toCentre), 0.999);
    });
    // Smoothing keeps the symmetry and every vertex in its cube.
    const SurfaceNet smooth = extractSurfaceNet(ids, s, 3);
    forEachCube(smooth, [&](const glm::ivec3& c) {
        if (!smooth.pattern(c)) return;
        const glm::vec3 p = smooth.vertex(c), q = smooth.vertex(glm::ivec3(1) - c);
        expectNear(p + q, glm::dvec3(3.0), 1e-5, "symmetric");
        for (int i = 0; i < 3; ++i) {
            EXPECT_GE(p[i], c[i] + 0.5f);
            EXPECT_LE(p[i], c[i] + 1.5f);
        }
    });
}

TEST(SurfaceNets, TwoTouchingVoxelsShareAQuadBetweenTheirMaterials) {
    const VolumeSize s{4, 3, 3};
    const auto ids = labels(s, [](int x, int y, int z) {
        if (y != 1 || z != 1) return 0;
        return x == 1 ? 1 : (x == 2 ? 2 : 0);
    });
    const SurfaceNet net = extractSurfaceNet(ids, s, 0);
    // The x edge from voxel (1,1,1) to (2,1,1): its quad joins cubes (1, 0|1, 0|1), bit k = 3
    // (axis x, offsets 1 along y and z) in cube (1,0,0).
    const glm::ivec3 cube(1, 0, 0);
    const int k = 3;
    ASSERT_TRUE(net.pattern(cube) >> k & 1);
    EXPECT_EQ(surfacenet::edgeLowVoxel(cube, k), glm::ivec3(1, 1, 1));
    EXPECT_EQ(surfacenet::faceMaterials(ids, s, cube, k), (std::array<int, 2>{1, 2}));
    for (const glm::ivec3& c : surfacenet::quadCubes({1, 1, 1}, 0)) {
        EXPECT_EQ(c.x, 1);
        EXPECT_TRUE(net.pattern(c) >> (2 * (1 - c.z) + (1 - c.y)) & 1) << c.y << " " << c.z;
    }
    // Cube (1,0,0): five crossed edges — the 1|2 edge, two air|1 edges along y and z at x = 1 and
    // two air|2 edges at x = 2; the mean of their midpoints is (2, 1.3, 1.3).
    EXPECT_EQ(bits(net.pattern(cube)), 5);
    expectNear(net.vertex(cube), {2.0, 1.3, 1.3}, 1e-6, "vertex");
    // Both voxels are enclosed: 12 surface cubes (x 0..2, y and z 0..1).
    EXPECT_EQ(net.surfaceCubes, 12);
}

TEST(SurfaceNets, APlaneIsFlatWithExactNormalsAndStaysFlatWhenSmoothed) {
    const VolumeSize s{6, 5, 4};
    const auto ids = labels(s, [](int x, int, int) { return x < 3 ? 1 : 2; });
    for (int smoothing : {0, 5}) {
        const SurfaceNet net = extractSurfaceNet(ids, s, smoothing);
        EXPECT_EQ(net.surfaceCubes, 6 * 5);
        forEachCube(net, [&](const glm::ivec3& c) {
            if (c.x != 2) {
                EXPECT_EQ(net.pattern(c), 0);
                return;
            }
            // Only x edges: bits 0..3, those whose line lies inside the volume.
            EXPECT_EQ(net.pattern(c) & ~0xF, 0);
            const int inY = (c.y >= 0 ? 1 : 0) + (c.y + 1 < s.y ? 1 : 0);
            const int inZ = (c.z >= 0 ? 1 : 0) + (c.z + 1 < s.z ? 1 : 0);
            EXPECT_EQ(bits(net.pattern(c)), inY * inZ);
            // Interior cubes: the cube centre in y, z; boundary cubes pinned to the volume face.
            auto expected = [&](int ci, int n) { return ci < 0 ? 0.0 : (ci >= n - 1 ? double(n) : ci + 1.0); };
            expectNear(net.vertex(c), {3.0, expected(c.y, s.y), expected(c.z, s.z)}, 1e-6, "vertex");
            expectNear(net.normal(c), {1.0, 0.0, 0.0}, 0.0, "normal");
        });
    }
}

TEST(SurfaceNets, ThreeMaterialCornerKeepsAllThreePairs) {
    const VolumeSize s{4, 4, 3};
    const auto ids = labels(s, [](int x, int y, int) { return x < 2 ? (y < 2 ? 1 : 2) : 3; });
    const SurfaceNet net = extractSurfaceNet(ids, s, 0);
    const glm::ivec3 cube(1, 1, 0);
    const int p = net.pattern(cube);
    std::set<std::array<int, 2>> pairs;
    for (int k = 0; k < 12; ++k)
        if (p >> k & 1) pairs.insert(surfacenet::faceMaterials(ids, s, cube, k));
    EXPECT_EQ(pairs, (std::set<std::array<int, 2>>{{1, 3}, {2, 3}, {1, 2}}));
    // Four x edges (1|3, 2|3) at x = 2 and two y edges (1|2) at x = 1.5: (11/6, 2, 1).
    EXPECT_EQ(bits(p), 6);
    expectNear(net.vertex(cube), {11.0 / 6.0, 2.0, 1.0}, 1e-6, "vertex");
    EXPECT_GT(glm::length(glm::dvec3(net.normal(cube))), 0.99);
}

TEST(SurfaceNets, VolumeBoundaryPinsVerticesAndAFullVolumeHasNoSurface) {
    const VolumeSize s{4, 4, 4};
    EXPECT_EQ(extractSurfaceNet(labels(s, [](int, int, int) { return 3; }), s, 4).surfaceCubes, 0);
    const auto ids = labels(s, [](int x, int, int) { return x < 2 ? 1 : 0; });
    const SurfaceNet net = extractSurfaceNet(ids, s, 8);
    EXPECT_EQ(net.surfaceCubes, 5 * 5);
    expectNear(net.vertex({1, -1, -1}), {2.0, 0.0, 0.0}, 0.0, "corner cube");
    expectNear(net.vertex({1, 3, 3}), {2.0, 4.0, 4.0}, 0.0, "far corner cube");
    expectNear(net.vertex({1, -1, 1}), {2.0, 0.0, 2.0}, 1e-6, "edge cube");
}

TEST(SurfaceNets, SmoothedVerticesStayInTheirCubes) {
    const VolumeSize s{9, 8, 7};
    std::uint32_t state = 12345;
    const auto ids = labels(s, [&](int, int, int) {
        state = state * 1664525u + 1013904223u;
        return int(state >> 29) % 4;
    });
    const SurfaceNet raw = extractSurfaceNet(ids, s, 0);
    const SurfaceNet net = extractSurfaceNet(ids, s, 20);
    EXPECT_GT(net.surfaceCubes, 300);
    int moved = 0;
    forEachCube(net, [&](const glm::ivec3& c) {
        EXPECT_EQ(net.pattern(c), raw.pattern(c));
        if (!net.pattern(c)) return;
        const glm::vec3 p = net.vertex(c);
        for (int i = 0; i < 3; ++i) {
            EXPECT_GE(p[i], std::max(0.f, c[i] + 0.5f));
            EXPECT_LE(p[i], std::min(float(s.x > 0 ? glm::ivec3(s.x, s.y, s.z)[i] : 0), c[i] + 1.5f));
        }
        moved += glm::length(p - raw.vertex(c)) > 1e-3f ? 1 : 0;
        const float n = glm::length(net.normal(c));
        EXPECT_TRUE(n == 0.f || std::abs(n - 1.f) < 2e-3f) << n;
    });
    EXPECT_GT(moved, 100);
}

TEST(SurfaceNets, BadInputIsAClearError) {
    EXPECT_THROW(extractSurfaceNet(std::vector<std::uint8_t>(7), {2, 2, 2}, 0), std::invalid_argument);
    EXPECT_THROW(extractSurfaceNet(std::vector<std::uint8_t>(8), {2, 2, 2}, -1), std::invalid_argument);
    EXPECT_THROW(extractSurfaceNet(std::vector<std::uint8_t>(8), {2, 2, 2}, kSurfaceNetMaxSmoothing + 1),
                 std::invalid_argument);
    // 1600 × 1600 × 100 voxels: 6.2 GB of surface textures, over the cap (and no texture built).
    const VolumeSize big{1600, 1600, 100};
    EXPECT_GT(surfaceNetBytes(big), kSurfaceNetMaxBytes);
    try {
        extractSurfaceNet(std::vector<std::uint8_t>(std::size_t(big.x) * big.y * big.z), big, 0);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "size");
        EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
    }
    EXPECT_EQ(surfaceNetBytes({128, 128, 128}), 129LL * 129 * 129 * 24);
}

} // namespace
} // namespace mvr
