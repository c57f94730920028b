// The production table builders against the independent classification oracle
// (src/render/oracle/ClassificationOracle.h), and the oracle itself against hand-computed answers.
// The oracle renderers (ReferenceRenderer, MaterialReference) classify with the oracle, so a bug in
// a builder the GPU uploads now shows as a GPU-vs-oracle difference too (tests/mutation/mutants.txt).
#include "core/MarchingCubesTables.h"
#include "core/Phantom.h"
#include "core/TfTextures.h"
#include "core/TransferFunction.h"
#include "core/derived/MaterialCleanup.h"
#include "core/derived/VoxelTables.h"
#include "render/oracle/ClassificationOracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace mvr;

namespace {

Rgba randomColor(std::mt19937& g) {
    std::uniform_real_distribution<float> u(0.f, 1.f);
    return {u(g), u(g), u(g), 0.2f + 0.8f * u(g)};
}

// Rectangles, convex and concave polygons, a self-intersecting bow-tie, gradients of both kinds
// with offsets and rotations (0°, 90° and in between), optionally the global alpha.
TransferFunction randomTf(std::uint32_t seed, bool globalAlpha) {
    std::mt19937 g(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    TransferFunction tf;
    for (int i = 0; i < 6; ++i) {
        TfRegion r;
        r.color = randomColor(g);
        if (i % 3 == 0) {
            r.shape = RegionShape::Rectangle;
            const double x = 0.6 * u(g), y = 0.6 * u(g);
            r.rectMin = {x, y};
            r.rectMax = {x + 0.1 + 0.3 * u(g), y + 0.1 + 0.3 * u(g)};
        } else {
            r.shape = RegionShape::Polygon;
            const glm::dvec2 c(0.2 + 0.6 * u(g), 0.2 + 0.6 * u(g));
            const int n = i == 4 ? 4 : 5 + int(4 * u(g));
            for (int k = 0; k < n; ++k) {
                const double a = 2.0 * 3.14159265358979 * k / n;
                const double rad = (k % 2 ? 0.08 : 0.2) + 0.1 * u(g); // star-shaped (concave)
                r.polygon.push_back(c + rad * glm::dvec2(std::cos(a), std::sin(a)));
            }
            if (i == 4) std::swap(r.polygon[1], r.polygon[2]); // bow-tie
        }
        if (i % 2 == 1) {
            r.gradient.enabled = true;
            r.gradient.type = i == 3 ? GradientType::Radial : GradientType::Band;
            r.gradient.xOffset = -0.3 + 0.6 * u(g);
            r.gradient.yOffset = -0.3 + 0.6 * u(g);
            r.gradient.width = 0.5 + u(g);
            r.gradient.height = 0.5 + u(g);
            r.gradient.rotationDeg = i == 1 ? 90.0 : (i == 5 ? 0.0 : 90.0 * u(g));
        }
        tf.addRegion(r);
    }
    if (globalAlpha) tf.setGlobalAlpha({true, 0.3f});
    for (int from = 0; from < tf.transitions().order(); ++from)
        for (int to = 0; to < tf.transitions().order(); ++to)
            tf.setTransition(from, to, randomColor(g)); // asymmetric: T[a][b] ≠ T[b][a]
    return tf;
}

Phantom smallPhantom(int n, int dims) {
    PhantomParams p;
    p.size = n;
    p.dims = dims;
    p.seed = 5;
    return makePhantom(p);
}

double maxDiff(const glm::dvec4& a, const glm::dvec4& b) {
    double m = 0;
    for (int k = 0; k < 4; ++k) m = std::max(m, std::abs(a[k] - b[k]));
    return m;
}

glm::dvec4 straight(const Rgba& c) { return {c.r, c.g, c.b, c.a}; }

} // namespace

// ---- the oracle against answers worked out by hand --------------------------------------------

TEST(ClassificationOracle, HandComputedColoursMaterialsAndGradients) {
    TransferFunction tf;
    TfRegion a;
    a.rectMin = {0.1, 0.1};
    a.rectMax = {0.5, 0.5};
    a.color = {1.f, 0.f, 0.f, 0.5f};
    tf.addRegion(a);
    TfRegion b;
    b.shape = RegionShape::Polygon;
    b.polygon = {{0.3, 0.3}, {0.9, 0.3}, {0.3, 0.9}}; // triangle x + y ≤ 1.2 above (0.3, 0.3)
    b.color = {0.f, 0.f, 1.f, 0.25f};
    tf.addRegion(b);
    const oracle::TfOracle o(tf);
    // Only a: (1, 0, 0, 0.5).
    EXPECT_EQ(o.colorAt({0.2, 0.2}), glm::dvec4(1, 0, 0, 0.5));
    // Both: α = 0.25 + 0.5·0.75 = 0.625; colour = (1·0.5·0.75, 0, 1·0.25) / 0.625 = (0.6, 0, 0.4).
    const glm::dvec4 both = o.colorAt({0.4, 0.4});
    EXPECT_NEAR(both.r, 0.6, 1e-12);
    EXPECT_NEAR(both.b, 0.4, 1e-12);
    EXPECT_NEAR(both.a, 0.625, 1e-12);
    EXPECT_EQ(o.materialAt({0.4, 0.4}), 2);  // the last containing region
    EXPECT_EQ(o.materialAt({0.2, 0.2}), 1);
    EXPECT_EQ(o.materialAt({0.8, 0.8}), 0);  // outside the triangle (x + y > 1.2)
    EXPECT_EQ(o.materialAt({0.5, 0.5}), 2);  // rectangle corner, inside the triangle too
    EXPECT_TRUE(o.inside(0, {0.5, 0.1}));    // rectangle edges are inclusive
    EXPECT_FALSE(o.inside(0, {0.5000001, 0.1}));
    EXPECT_EQ(o.colorAt({0.95, 0.05}), glm::dvec4(0.0));

    // A band gradient peaks (1) at the region's centre column and is exp(−½) one σ beside it.
    TfRegion band = a;
    band.gradient.enabled = true;
    TransferFunction tg;
    tg.addRegion(band);
    const oracle::TfOracle og(tg);
    EXPECT_NEAR(og.gradient(0, {0.3, 0.2}), 1.0, 1e-12);
    EXPECT_NEAR(og.gradient(0, {0.3 + 0.4 * 0.117, 0.45}), std::exp(-0.5), 1e-9);
    // Rotated by 90° the band varies along y: peak on the centre row, anywhere along x.
    band.gradient.rotationDeg = 90.0;
    tg.setRegion(0, band);
    EXPECT_NEAR(og.gradient(0, {0.12, 0.3}), 1.0, 1e-12);
    EXPECT_NEAR(og.gradient(0, {0.45, 0.3 + 0.4 * 0.117}), std::exp(-0.5), 1e-9);
    // A positive y offset moves a radial peak up: offset 0.25 → peak at t = 0.75.
    band.gradient = {};
    band.gradient.enabled = true;
    band.gradient.type = GradientType::Radial;
    band.gradient.yOffset = 0.25;
    tg.setRegion(0, band);
    EXPECT_NEAR(og.gradient(0, {0.3, 0.1 + 0.75 * 0.4}), 1.0, 1e-12);
    EXPECT_NEAR(og.alpha(0, {0.3, 0.1 + 0.75 * 0.4}), 0.5, 1e-7);
    // Global alpha replaces the region's own alpha.
    tg.setGlobalAlpha({true, 0.2f});
    EXPECT_NEAR(og.alpha(0, {0.3, 0.1 + 0.75 * 0.4}), 0.2, 1e-7);
    // Transitions: row = from, column = to; outside the matrix transparent black.
    tf.setTransition(1, 2, {0.1f, 0.2f, 0.3f, 0.4f});
    EXPECT_NEAR(o.transition(1, 2).g, 0.2, 1e-7);
    EXPECT_EQ(o.transition(2, 1).a, 0.0);
    EXPECT_EQ(o.transition(7, 1), glm::dvec4(0.0));
    // Nearest texel: ⌊u·S⌋ clamped.
    EXPECT_EQ(oracle::nearestTexel(0.0, 8), 0);
    EXPECT_EQ(oracle::nearestTexel(0.124, 8), 0);
    EXPECT_EQ(oracle::nearestTexel(0.125, 8), 1);
    EXPECT_EQ(oracle::nearestTexel(1.0, 8), 7);
    EXPECT_EQ(oracle::nearestTexel(std::nan(""), 8), 0);
    for (double u : {-0.5, 0.0, 0.124, 0.125, 0.5, 0.999, 1.0, 1.5, std::nan("")}) // the production lookup
        EXPECT_EQ(texelIndex(u, 8), oracle::nearestTexel(u, 8)) << u;
}

TEST(ClassificationOracle, HandComputedBilinearAndClutter) {
    TransferFunction tf;
    TfRegion r;
    r.rectMin = {0.0, 0.0};
    r.rectMax = {0.5, 1.0}; // the left column of a 2×2 grid
    r.color = {1.f, 1.f, 0.f, 0.8f};
    tf.addRegion(r);
    const oracle::ColorGrid g(oracle::TfOracle(tf), 2);
    EXPECT_LT(maxDiff(g.premultiplied(0, 0), glm::dvec4(0.8, 0.8, 0.0, 0.8)), 1e-7);
    EXPECT_EQ(g.premultiplied(1, 0), glm::dvec4(0.0));
    // Half-way between the columns: alpha halves, colour stays (premultiplied filtering).
    const glm::dvec4 mid = g.sample(0.5, 0.5);
    EXPECT_NEAR(mid.a, 0.4, 1e-7);
    EXPECT_NEAR(mid.r, 1.0, 1e-7);
    EXPECT_NEAR(g.sample(0.0, 0.0).a, 0.8, 1e-7); // clamped at the border

    // 3×3×3 of 1s with a 2 in the centre: the centre is isolated and becomes 1; a 2 in a corner
    // with neighbours 1, 1, 3 becomes 1; a pair of 2s stays.
    std::vector<std::uint8_t> ids(27, 1);
    ids[13] = 2;
    ids[0] = 2;
    ids[1] = 3;
    const std::vector<std::uint8_t> out = oracle::withoutIsolatedVoxels(ids, {3, 3, 3});
    EXPECT_EQ(out[13], 1);
    EXPECT_EQ(out[0], 1);
    EXPECT_EQ(out[1], 1); // neighbours 2, 1, 1, 1 → 1
    std::vector<std::uint8_t> pair(27, 1);
    pair[13] = pair[14] = 2;
    EXPECT_EQ(oracle::withoutIsolatedVoxels(pair, {3, 3, 3}), pair);
    // A tie between two neighbour materials goes to the lower ID.
    std::vector<std::uint8_t> line = {5, 9, 4}; // 1×1×3... along x: middle has neighbours 5 and 4
    EXPECT_EQ(oracle::withoutIsolatedVoxels(line, {3, 1, 1})[1], 4);
}

// ---- the production builders against the oracle ---------------------------------------------

TEST(ClassificationOracle, RasterisedColourTfEqualsTheTfAtEveryTexelCentre) {
    for (std::uint32_t seed : {1u, 2u, 3u})
        for (bool global : {false, true}) {
            const TransferFunction tf = randomTf(seed, global);
            const oracle::TfOracle o(tf);
            const int size = 96;
            const ColorTfImage img = rasterizeColorTf(tf, size);
            const oracle::ColorGrid grid(o, size);
            double worst = 0;
            int painted = 0;
            for (int row = 0; row < size; ++row)
                for (int x = 0; x < size; ++x) {
                    const glm::dvec4 want = o.colorAt({oracle::texelCentre(x, size), oracle::texelCentre(row, size)});
                    const glm::dvec4 got = straight(img.at(x, row));
                    worst = std::max(worst, want.a > 0 ? maxDiff(got, want) : got.a);
                    painted += want.a > 0 ? 1 : 0;
                }
            EXPECT_LT(worst, 1e-6) << "seed " << seed << " global " << global;
            EXPECT_GT(painted, size * size / 10) << "the random TF must cover a real part of the plane";
            // Bilinear lookup (the shaders' lookupColorTf twin) at arbitrary positions.
            std::mt19937 g(seed);
            std::uniform_real_distribution<double> u(-0.05, 1.05);
            for (int k = 0; k < 2000; ++k) {
                const double x = u(g), y = u(g);
                ASSERT_LT(maxDiff(sampleColorTfBilinear(img, x, y), grid.sample(x, y)), 1e-6) << x << ", " << y;
            }
        }
}

TEST(ClassificationOracle, RasterisedMaterialIdsAndTransitionsEqualTheTf) {
    for (std::uint32_t seed : {4u, 5u}) {
        const TransferFunction tf = randomTf(seed, false);
        const oracle::TfOracle o(tf);
        const int size = 128;
        const MaterialIdImage img = rasterizeMaterialIds(tf, size);
        const oracle::MaterialGrid grid(o, size);
        int mismatches = 0, distinct = 0;
        std::array<bool, 8> seen{};
        for (int row = 0; row < size; ++row)
            for (int x = 0; x < size; ++x) {
                mismatches += img.at(x, row) != grid.at(x, row) ? 1 : 0;
                seen[std::size_t(grid.at(x, row))] = true;
            }
        for (bool b : seen) distinct += b ? 1 : 0;
        EXPECT_EQ(mismatches, 0) << "seed " << seed;
        EXPECT_GE(distinct, 5) << "air and most of the six materials must appear";
        const TransitionImage t = rasterizeTransitions(tf), want = oracle::transitionImage(o);
        int cells = 0;
        for (int from = 0; from < TransitionImage::kSize; ++from)
            for (int to = 0; to < TransitionImage::kSize; ++to)
                cells += straight(t.at(to, from)) == straight(want.at(to, from)) ? 0 : 1;
        EXPECT_EQ(cells, 0);
        EXPECT_NE(straight(want.at(2, 1)), straight(want.at(1, 2))) << "the test TF must be asymmetric";
    }
}

TEST(ClassificationOracle, PerVoxelTablesEqualTheOracles) {
    const Phantom ph = smallPhantom(20, 5);
    ASSERT_GT(ph.volume.maskedCount(), 0) << "the phantom's background must be masked (masked voxels are tested)";
    for (bool global : {false, true}) {
        TransferFunction tf = ph.tf;
        if (global) { // plus global alpha and a radial-gradient lasso over most of the plane
            tf.setGlobalAlpha({true, 0.3f});
            TfRegion lasso;
            lasso.shape = RegionShape::Polygon;
            lasso.polygon = {{0.05, 0.1}, {0.9, 0.05}, {0.95, 0.9}, {0.5, 0.6}, {0.1, 0.95}};
            lasso.color = {0.2f, 0.9f, 0.4f, 0.6f};
            lasso.gradient.enabled = true;
            lasso.gradient.type = GradientType::Radial;
            lasso.gradient.rotationDeg = 30.0;
            lasso.gradient.width = 2.0;
            tf.addRegion(lasso);
            TfRegion edge; // the right and top edges of the plane: u or v = 1 is the last texel
            edge.rectMin = {0.97, 0.0};
            edge.rectMax = {1.0, 1.0};
            edge.color = {1.f, 0.f, 1.f, 0.7f};
            tf.addRegion(edge);
            edge.rectMin = {0.0, 0.97};
            tf.addRegion(edge);
        }
        const oracle::TfOracle o(tf);
        const oracle::ColorGrid grid(o, kColorTfSize);
        const std::vector<float> got = premultipliedColorVolume(ph.volume, ph.embedding, rasterizeColorTf(tf));
        const std::vector<float> want = oracle::voxelColors(ph.volume, ph.embedding, grid);
        ASSERT_EQ(got.size(), want.size());
        double worst = 0;
        std::int64_t coloured = 0;
        for (std::size_t i = 0; i < got.size(); ++i) {
            worst = std::max(worst, std::abs(double(got[i]) - want[i]));
            if (i % 4 == 3) coloured += want[i] > 0.f ? 1 : 0;
        }
        EXPECT_LT(worst, 1e-6);
        const std::int64_t unmasked = ph.volume.voxelCount() - ph.volume.maskedCount();
        EXPECT_GE(coloured, unmasked / 5) << "a real share of the voxels must be coloured";

        const MaterialIdImage ids = rasterizeMaterialIds(tf);
        const oracle::MaterialGrid mgrid(o, kMaterialIdSize);
        const std::vector<std::uint8_t> mats = materialVolume(ph.volume, ph.embedding, ids);
        EXPECT_EQ(mats, oracle::voxelMaterials(ph.volume, ph.embedding, mgrid));
        EXPECT_EQ(removeIsolatedVoxels(mats, ph.volume.size()),
                  oracle::withoutIsolatedVoxels(mats, {ph.volume.width(), ph.volume.height(), ph.volume.depth()}));
    }
    EXPECT_EQ(embeddingVolume(ph.volume, ph.embedding), oracle::voxelEmbedding(ph.volume, ph.embedding));
    for (int k = 0; k < ph.volume.dims(); ++k) {
        EXPECT_EQ(channelVolume(ph.volume, k), oracle::voxelChannel(ph.volume, k)) << "channel " << k;
        const glm::dvec2 r = oracle::channelRange(ph.volume, k);
        EXPECT_EQ(double(ph.volume.unmaskedRange(k).min), r.x) << "channel " << k;
        EXPECT_EQ(double(ph.volume.unmaskedRange(k).max), r.y) << "channel " << k;
    }
}

TEST(ClassificationOracle, ClutterRemovalEqualsTheOracleOnNoisyVolumes) {
    std::mt19937 g(11);
    for (int trial = 0; trial < 20; ++trial) {
        const glm::ivec3 size(1 + int(g() % 7), 1 + int(g() % 7), 1 + int(g() % 7));
        std::vector<std::uint8_t> ids(std::size_t(size.x * size.y * size.z));
        for (auto& m : ids) m = std::uint8_t(g() % 4); // many isolated voxels and ties
        const std::vector<std::uint8_t> want = oracle::withoutIsolatedVoxels(ids, size);
        EXPECT_EQ(removeIsolatedVoxels(ids, {size.x, size.y, size.z}), want) << size.x << "x" << size.y << "x" << size.z;
    }
}

// Marching cubes from first principles: the corner/edge numbering, the edge table (edges whose
// corners differ), and every case's triangles separate the corners that differ — a segment
// between two points near corners a and b crosses the case's triangles an odd number of times
// exactly when a and b are on different sides. Points within L1 distance < ½ of a corner are on
// that corner's side: every triangle vertex is an edge midpoint, at L1 distance ≥ ½ of every
// corner, and L1 distance from a corner is linear inside the cube.
TEST(ClassificationOracle, MarchingCubesTablesFromFirstPrinciples) {
    for (int c = 0; c < 8; ++c) {
        const glm::ivec3 o = oracle::mcCorner(c);
        EXPECT_EQ(glm::ivec3(mc::kCornerOffsets[std::size_t(c)][0], mc::kCornerOffsets[std::size_t(c)][1],
                             mc::kCornerOffsets[std::size_t(c)][2]),
                  o);
    }
    for (int e = 0; e < 12; ++e) {
        const std::array<int, 2> ends = oracle::mcEdge(e);
        EXPECT_EQ(mc::kEdgeCorners[std::size_t(e)][0], ends[0]);
        EXPECT_EQ(mc::kEdgeCorners[std::size_t(e)][1], ends[1]);
        const glm::ivec3 d = oracle::mcCorner(ends[1]) - oracle::mcCorner(ends[0]);
        EXPECT_EQ(std::abs(d.x) + std::abs(d.y) + std::abs(d.z), 1) << "edge " << e << " joins adjacent corners";
    }
    std::mt19937 g(3);
    std::uniform_real_distribution<double> u(0.0, 0.15);
    int segments = 0;
    for (int index = 0; index < 256; ++index) {
        EXPECT_EQ(int(mc::kEdgeTable[std::size_t(index)]), oracle::mcCrossedEdges(index)) << "case " << index;
        int used = 0;
        const auto& row = mc::kTriTable[std::size_t(index)];
        int k = 0;
        for (; k < 16 && row[std::size_t(k)] >= 0; ++k) used |= 1 << row[std::size_t(k)];
        EXPECT_EQ(k % 3, 0) << "case " << index;
        EXPECT_EQ(used, oracle::mcCrossedEdges(index)) << "case " << index << ": triangles use exactly the crossed edges";
        EXPECT_EQ(mc::triangleCount(index), k / 3);
        auto near = [&](int c) {
            const glm::dvec3 o(oracle::mcCorner(c));
            return o + glm::dvec3(o.x > 0 ? -u(g) : u(g), o.y > 0 ? -u(g) : u(g), o.z > 0 ? -u(g) : u(g));
        };
        for (int a = 0; a < 8; ++a)
            for (int b = a + 1; b < 8; ++b) {
                const bool differ = ((index >> a) & 1) != ((index >> b) & 1);
                const int hits = oracle::mcSegmentCrossings(row, near(a), near(b));
                EXPECT_EQ(hits % 2 == 1, differ) << "case " << index << " corners " << a << ", " << b << ": " << hits;
                ++segments;
            }
    }
    EXPECT_EQ(segments, 256 * 28);
    // The case index: bit c for each corner unlike the current material.
    EXPECT_EQ(oracle::mcCase({1, 1, 2, 1, 1, 1, 1, 0}, 1), (1 << 2) | (1 << 7));
}
