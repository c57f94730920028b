#include "core/TfTextures.h"

#include "core/tf/TfTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

namespace mvr {
namespace {

using tftest::centre;
using tftest::lasso;
using tftest::rect;

constexpr Rgba kRed{1.f, 0.f, 0.f, 0.5f};
constexpr Rgba kBlue{0.f, 0.f, 1.f, 0.5f};

using Texels = std::set<std::pair<int, int>>; // (x, row)

Texels covered(const MaterialIdImage& img, int id) {
    Texels out;
    for (int r = 0; r < img.size; ++r)
        for (int x = 0; x < img.size; ++x)
            if (img.at(x, r) == id) out.insert({x, r});
    return out;
}

bool bitEqual(const Rgba& a, const Rgba& b) { return std::memcmp(&a, &b, sizeof(Rgba)) == 0; }

// ---- orientation and resampling -------------------------------------------------------------

TEST(TfTextures, BottomLeftRegionCoversRowZero) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.25, 0.25}, kRed));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 8);
    EXPECT_EQ(covered(ids, 1), (Texels{{0, 0}, {1, 0}, {0, 1}, {1, 1}}));
    const ColorTfImage col = rasterizeColorTf(tf, 8);
    EXPECT_EQ(col.at(1, 1), kRed);
    EXPECT_EQ(col.at(0, 7), Rgba{}); // top-left stays empty: y is up
    EXPECT_EQ(col.at(1, 6), Rgba{});
}

// docs/decisions.md D16: bilinear filtering of straight colour towards an empty (black, α 0) texel halved the
// colour at a region's edge (dark fringes in `embedded` and `full`); filtered premultiplied, the
// edge keeps its colour and only its alpha fades.
TEST(TfTextures, BilinearLookupFadesARegionEdgeWithoutDarkeningIt) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 1.0}, Rgba{1.f, 0.5f, 0.f, 0.3f}));
    const ColorTfImage col = rasterizeColorTf(tf, 8); // texels 0…3 inside, 4…7 empty
    ASSERT_EQ(col.at(3, 2).a, 0.3f);
    ASSERT_EQ(col.at(4, 2), Rgba{});
    for (const double f : {0.25, 0.5, 0.75}) {
        const double u = (3.5 + f) / 8.0; // between the centres of texels 3 and 4
        const glm::dvec4 c = sampleColorTfBilinear(col, u, 0.5);
        EXPECT_NEAR(c.r, 1.0, 1e-6) << f;
        EXPECT_NEAR(c.g, 0.5, 1e-6) << f;
        EXPECT_NEAR(c.b, 0.0, 1e-6) << f;
        EXPECT_NEAR(c.a, 0.3 * (1.0 - f), 1e-6) << f;
    }
    EXPECT_EQ(sampleColorTfBilinear(col, 7.0 / 8.0, 0.5), glm::dvec4(0.0)); // all empty: nothing
    // Two colours meet: the mix is weighted by their alphas.
    tf.addRegion(rect({0.5, 0.0}, {1.0, 1.0}, Rgba{0.f, 0.f, 1.f, 0.1f}));
    const ColorTfImage two = rasterizeColorTf(tf, 8);
    const glm::dvec4 m = sampleColorTfBilinear(two, 4.0 / 8.0, 0.5);
    EXPECT_NEAR(m.a, 0.2, 1e-6);
    EXPECT_NEAR(m.r, 0.75, 1e-6); // 0.3 / (0.3 + 0.1)
    EXPECT_NEAR(m.b, 0.25, 1e-6);
}

// docs/decisions.md D15: the reference uploaded 512×511, losing the top row.
TEST(TfTextures, TopRowIsPresent) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.9}, {1.0, 1.0}, kBlue));
    const ColorTfImage col = rasterizeColorTf(tf);
    ASSERT_EQ(col.size, 512);
    ASSERT_EQ(col.texels.size(), std::size_t(512) * 512);
    // Centres (r + ½)/512 ≥ 0.9 from r = 461 up to the last row.
    for (int x : {0, 255, 511}) {
        EXPECT_EQ(col.at(x, 511), kBlue);
        EXPECT_EQ(col.at(x, 461), kBlue);
        EXPECT_EQ(col.at(x, 460), Rgba{});
    }
    const MaterialIdImage ids = rasterizeMaterialIds(tf);
    ASSERT_EQ(ids.size, 1024);
    ASSERT_EQ(ids.texels.size(), std::size_t(1024) * 1024);
    EXPECT_EQ(ids.at(0, 1023), 1);
    EXPECT_EQ(ids.at(1023, 1023), 1);
    EXPECT_EQ(ids.at(0, 922), 1); // 922.5/1024 ≥ 0.9 > 921.5/1024
    EXPECT_EQ(ids.at(0, 921), 0);
}

TEST(TfTextures, RectangleEdgesIncludeTexelCentres) {
    TransferFunction tf;
    // S = 4: centres 0.125, 0.375, 0.625, 0.875; both x edges hit centres exactly.
    tf.addRegion(rect({0.375, 0.125}, {0.625, 0.875}));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 4);
    Texels want;
    for (int r = 0; r < 4; ++r) want.insert({{1, r}, {2, r}});
    EXPECT_EQ(covered(ids, 1), want);

    TransferFunction inner; // a hair inside the same centres: no texel at all
    inner.addRegion(rect({0.3750001, 0.1250001}, {0.6249999, 0.8749999}));
    EXPECT_TRUE(covered(rasterizeMaterialIds(inner, 4), 1).empty());
}

TEST(TfTextures, OverlapLaterWinsAndColoursBlend) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, kRed));
    tf.addRegion(rect({0.4, 0.4}, {1.0, 1.0}, kBlue));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 10);
    EXPECT_EQ(ids.at(1, 1), 1);
    EXPECT_EQ(ids.at(5, 5), 2); // centre 0.55 in both
    EXPECT_EQ(ids.at(9, 9), 2);
    EXPECT_EQ(ids.at(9, 0), 0);
    const Rgba c = rasterizeColorTf(tf, 10).at(5, 5);
    EXPECT_NEAR(c.r, 1.0 / 3.0, 1e-6);
    EXPECT_NEAR(c.g, 0.0, 1e-6);
    EXPECT_NEAR(c.b, 2.0 / 3.0, 1e-6);
    EXPECT_NEAR(c.a, 0.75, 1e-6);
}

// ---- lassos ---------------------------------------------------------------------------------

TEST(TfTextures, TriangleLasso) {
    TransferFunction tf;
    tf.addRegion(lasso(tftest::triangle09()));
    // S = 4: inside iff centre x + y < 0.9 ⇔ x + r ≤ 2
    EXPECT_EQ(covered(rasterizeMaterialIds(tf, 4), 1), (Texels{{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {0, 2}}));
}

TEST(TfTextures, ConcaveLassoLeavesTheNotchEmpty) {
    TransferFunction tf;
    tf.addRegion(lasso(tftest::lShape()));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 4);
    for (int r = 0; r < 4; ++r)
        for (int x = 0; x < 4; ++x) EXPECT_EQ(ids.at(x, r), (x >= 2 && r >= 2) ? 0 : 1) << x << "," << r;
}

TEST(TfTextures, BowTieLassoUnderEvenOdd) {
    TransferFunction tf;
    tf.addRegion(lasso(tftest::bowTie()));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 8);
    // Inside iff |y − ½| < |x − ½|, i.e. |r − 3.5| < |x − 3.5|; the diagonals are edges (skipped).
    for (int r = 0; r < 8; ++r)
        for (int x = 0; x < 8; ++x) {
            const double dy = std::abs(r - 3.5), dx = std::abs(x - 3.5);
            if (dx == dy) continue;
            EXPECT_EQ(ids.at(x, r), dy < dx ? 1 : 0) << x << "," << r;
        }
}

TEST(TfTextures, PentagramCentreIsAir) {
    TransferFunction tf;
    tf.addRegion(lasso(tftest::pentagram()));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 20);
    EXPECT_EQ(ids.at(10, 9), 0);  // (0.525, 0.475): inner pentagon, winding 2
    EXPECT_EQ(ids.at(10, 17), 1); // (0.525, 0.875): top arm
    EXPECT_EQ(ids.at(2, 11), 1);  // (0.125, 0.575): left arm
    EXPECT_EQ(ids.at(2, 12), 0);  // (0.125, 0.625): just above the arm's top edge y = 0.62
}

// Every texel equals the point query at its centre, for any mix of shapes: the bounding-box and
// scanline shortcuts of the rasteriser must not change a single texel.
TEST(TfTextures, TexelsEqualPointQueriesAtCentres) {
    TransferFunction tf;
    TfRegion a = rect({-0.2, 0.1}, {0.55, 0.7}, {0.9f, 0.2f, 0.1f, 0.6f});
    a.gradient.enabled = true;
    a.gradient.rotationDeg = 30.0;
    a.gradient.width = 1.7;
    tf.addRegion(a);
    TfRegion b = lasso(tftest::lShape(), {0.1f, 0.8f, 0.3f, 0.4f});
    b.gradient.enabled = true;
    b.gradient.type = GradientType::Radial;
    b.gradient.xOffset = -0.2;
    tf.addRegion(b);
    tf.addRegion(lasso(tftest::pentagram(), {0.2f, 0.2f, 0.9f, 0.7f}));
    tf.addRegion(lasso(tftest::bowTie(), {1.f, 1.f, 0.f, 0.3f}));
    tf.addRegion(lasso(tftest::hourglass(), {0.f, 1.f, 1.f, 0.2f}));
    tf.addRegion(lasso({{0.3, -0.4}, {1.3, 0.2}, {0.9, 1.2}, {0.6, 0.3}}, {0.5f, 0.5f, 0.5f, 1.f}));
    tf.addRegion(rect({0.7, 0.7}, {0.71, 0.71}, {0.f, 0.f, 0.f, 1.f})); // smaller than a texel
    for (int size : {1, 7, 37, 64}) {
        const MaterialIdImage ids = rasterizeMaterialIds(tf, size);
        const ColorTfImage col = rasterizeColorTf(tf, size);
        for (int r = 0; r < size; ++r)
            for (int x = 0; x < size; ++x) {
                const glm::dvec2 p(centre(x, size), centre(r, size));
                ASSERT_EQ(int(ids.at(x, r)), tf.materialAt(p)) << size << ": " << x << "," << r;
                const Rgba want = tf.colorAt(p);
                ASSERT_TRUE(bitEqual(col.at(x, r), want)) << size << ": " << x << "," << r;
            }
    }
}

// ---- state hygiene --------------------------------------------------------------------------

// docs/decisions.md D15: the reference never cleared its offscreen images.
TEST(TfTextures, BackgroundIsExactlyZero) {
    const TransferFunction empty;
    for (int size : {3, 64, 512}) {
        const ColorTfImage col = rasterizeColorTf(empty, size);
        ASSERT_EQ(col.texels.size(), std::size_t(size) * std::size_t(size));
        for (const Rgba& t : col.texels) ASSERT_TRUE(bitEqual(t, Rgba{}));
        const MaterialIdImage ids = rasterizeMaterialIds(empty, size);
        ASSERT_EQ(ids.texels.size(), std::size_t(size) * std::size_t(size));
        for (std::uint8_t t : ids.texels) ASSERT_EQ(t, 0);
    }
    TransferFunction tf;
    tf.addRegion(rect({0.25, 0.25}, {0.5, 0.5}, kRed));
    const ColorTfImage a = rasterizeColorTf(tf, 64), b = rasterizeColorTf(tf, 64);
    ASSERT_EQ(std::memcmp(a.texels.data(), b.texels.data(), a.texels.size() * sizeof(Rgba)), 0);
    EXPECT_TRUE(bitEqual(a.at(0, 0), Rgba{}));
    EXPECT_TRUE(bitEqual(a.at(63, 63), Rgba{}));
}

// docs/decisions.md D15: the reference rebuilt the material volume from the previous material image. Each
// table here is a function of the current TF alone, whichever was rebuilt first.
TEST(TfTextures, TablesFollowTheCurrentTfInAnyOrder) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.25, 0.25}, kRed));
    (void)rasterizeColorTf(tf, 8);
    const MaterialIdImage before = rasterizeMaterialIds(tf, 8);
    tf.setRegion(0, rect({0.75, 0.75}, {1.0, 1.0}, kRed));
    const ColorTfImage colFirst = rasterizeColorTf(tf, 8);
    const MaterialIdImage idsAfter = rasterizeMaterialIds(tf, 8);
    EXPECT_EQ(covered(idsAfter, 1), (Texels{{6, 6}, {7, 6}, {6, 7}, {7, 7}}));
    EXPECT_EQ(idsAfter.at(0, 0), 0);
    EXPECT_EQ(colFirst.at(7, 7), kRed);
    EXPECT_EQ(colFirst.at(0, 0), Rgba{});
    EXPECT_NE(before.texels, idsAfter.texels);
}

// ---- materials ------------------------------------------------------------------------------

TEST(MaterialIds, Id255IsRasterised) {
    TransferFunction tf;
    // 255 thin columns; region i covers texel column i of a 256-wide image.
    for (int i = 0; i < 255; ++i) tf.addRegion(rect({centre(i, 256) - 1e-4, 0.0}, {centre(i, 256) + 1e-4, 1.0}));
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 256);
    for (int x : {0, 127, 128, 200, 254}) EXPECT_EQ(int(ids.at(x, 100)), x + 1) << x;
    EXPECT_EQ(ids.at(254, 255), 255);
    EXPECT_EQ(ids.at(255, 0), 0);
}

// ---- transitions ----------------------------------------------------------------------------

TEST(TransitionTexture, AddressedByToAlongXAndFromAlongY) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}));
    tf.addRegion(rect({0.5, 0.5}, {1.0, 1.0}));
    const Rgba oneToTwo{0.1f, 0.2f, 0.3f, 0.4f}, twoToOne{0.9f, 0.8f, 0.7f, 0.6f}, airToOne{1.f, 0.f, 1.f, 1.f};
    tf.setTransition(1, 2, oneToTwo);
    tf.setTransition(2, 1, twoToOne);
    tf.setTransition(0, 1, airToOne);
    const TransitionImage img = rasterizeTransitions(tf);
    ASSERT_EQ(img.texels.size(), std::size_t(256) * 256);
    EXPECT_EQ(img.at(2, 1), oneToTwo); // at(to, from)
    EXPECT_EQ(img.at(1, 2), twoToOne);
    EXPECT_EQ(img.texels[1 * 256 + 2], oneToTwo); // row = from, column = to
    EXPECT_EQ(img.texels[0 * 256 + 1], airToOne);
    EXPECT_EQ(img.at(0, 0), MaterialTransitionTable::kDefaultCell);
    EXPECT_EQ(img.at(2, 2), MaterialTransitionTable::kDefaultCell);
    // Outside the 3×3 table: transparent black, not the grey default.
    for (auto [to, from] : {std::pair{3, 0}, std::pair{0, 3}, std::pair{3, 3}, std::pair{255, 255}, std::pair{2, 200}})
        EXPECT_TRUE(bitEqual(img.at(to, from), Rgba{})) << to << "," << from;
}

TEST(TransitionTexture, FullTableFillsTheTexture) {
    TransferFunction tf;
    for (int i = 0; i < 255; ++i) tf.addRegion(rect({0.0, 0.0}, {1.0, 1.0}));
    tf.setTransition(255, 254, {0.f, 1.f, 0.f, 1.f});
    const TransitionImage img = rasterizeTransitions(tf);
    EXPECT_EQ(img.at(254, 255), (Rgba{0.f, 1.f, 0.f, 1.f}));
    EXPECT_EQ(img.at(255, 255), MaterialTransitionTable::kDefaultCell);
}

// ---- lookup and arguments -------------------------------------------------------------------

TEST(TfTextures, TexelIndexClampsAndFloors) {
    EXPECT_EQ(texelIndex(-0.1, 8), 0);
    EXPECT_EQ(texelIndex(0.0, 8), 0);
    EXPECT_EQ(texelIndex(0.1249, 8), 0);
    EXPECT_EQ(texelIndex(0.125, 8), 1);
    EXPECT_EQ(texelIndex(0.999, 8), 7);
    EXPECT_EQ(texelIndex(1.0, 8), 7);
    EXPECT_EQ(texelIndex(7.5, 8), 7);
    EXPECT_EQ(texelIndex(std::numeric_limits<double>::quiet_NaN(), 8), 0);
    EXPECT_EQ(texelIndex(std::numeric_limits<double>::infinity(), 8), 7);
    for (int x = 0; x < 512; ++x) ASSERT_EQ(texelIndex(centre(x, 512), 512), x);
    EXPECT_THROW((void)texelIndex(0.5, 0), std::invalid_argument);
}

TEST(TfTextures, RejectsBadSizes) {
    const TransferFunction tf;
    EXPECT_THROW((void)rasterizeColorTf(tf, 0), std::invalid_argument);
    EXPECT_THROW((void)rasterizeMaterialIds(tf, -4), std::invalid_argument);
    EXPECT_THROW((void)rasterizeMaterialIds(tf, 1 << 20), std::invalid_argument);
}

} // namespace
} // namespace mvr
