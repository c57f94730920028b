#include "core/TransferFunction.h"

#include "core/tf/TfTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvr {
namespace {

using tftest::lasso;
using tftest::rect;

constexpr Rgba kRed{1.f, 0.f, 0.f, 0.5f};
constexpr Rgba kBlue{0.f, 0.f, 1.f, 0.5f};
constexpr Rgba kGreen{0.f, 1.f, 0.f, 0.25f};

void expectRgba(const Rgba& got, const Rgba& want, float tol = 1e-6f) {
    EXPECT_NEAR(got.r, want.r, tol);
    EXPECT_NEAR(got.g, want.g, tol);
    EXPECT_NEAR(got.b, want.b, tol);
    EXPECT_NEAR(got.a, want.a, tol);
}

// ---- geometry -------------------------------------------------------------------------------

TEST(TfRegionGeometry, RectangleIsClosed) {
    const TfRegion r = rect({0.25, 0.5}, {0.75, 1.0});
    EXPECT_TRUE(r.contains({0.25, 0.5}));
    EXPECT_TRUE(r.contains({0.75, 1.0}));
    EXPECT_TRUE(r.contains({0.5, 0.75}));
    EXPECT_FALSE(r.contains({0.2499999, 0.75}));
    EXPECT_FALSE(r.contains({0.5, 1.0000001}));
    EXPECT_FALSE(r.contains({std::nan(""), 0.75}));
}

TEST(TfRegionGeometry, Bounds) {
    EXPECT_EQ(rect({0.1, 0.2}, {0.3, 0.4}).boundsMin(), glm::dvec2(0.1, 0.2));
    const TfRegion l = lasso({{0.3, 0.9}, {0.1, 0.2}, {0.7, 0.4}});
    EXPECT_EQ(l.boundsMin(), glm::dvec2(0.1, 0.2));
    EXPECT_EQ(l.boundsMax(), glm::dvec2(0.7, 0.9));
}

TEST(TfRegionGeometry, Triangle) {
    const TfRegion r = lasso(tftest::triangle09());
    EXPECT_TRUE(r.contains({0.1, 0.1}));
    EXPECT_TRUE(r.contains({0.44, 0.44}));
    EXPECT_FALSE(r.contains({0.46, 0.46})); // beyond x + y = 0.9 but inside the bounding box
    EXPECT_FALSE(r.contains({0.8, 0.8}));
    EXPECT_FALSE(r.contains({-0.1, 0.1}));
}

TEST(TfRegionGeometry, ConcaveL) {
    const TfRegion r = lasso(tftest::lShape());
    EXPECT_TRUE(r.contains({0.25, 0.25}));
    EXPECT_TRUE(r.contains({0.75, 0.25}));
    EXPECT_TRUE(r.contains({0.25, 0.75}));
    EXPECT_FALSE(r.contains({0.75, 0.75})); // the notch: a bounding-box test would fill it
    EXPECT_FALSE(r.contains({0.51, 0.51}));
}

TEST(TfRegionGeometry, BowTieUnderEvenOdd) {
    const TfRegion r = lasso(tftest::bowTie());
    EXPECT_TRUE(r.contains({0.1, 0.5}));  // left wedge
    EXPECT_TRUE(r.contains({0.9, 0.5}));  // right wedge
    EXPECT_FALSE(r.contains({0.5, 0.1})); // bottom
    EXPECT_FALSE(r.contains({0.5, 0.9})); // top
    EXPECT_TRUE(r.contains({0.3, 0.45}));
    EXPECT_FALSE(r.contains({0.45, 0.3}));
}

TEST(TfRegionGeometry, Hourglass) {
    const TfRegion r = lasso(tftest::hourglass());
    EXPECT_TRUE(r.contains({0.5, 0.1}));
    EXPECT_TRUE(r.contains({0.5, 0.9}));
    EXPECT_FALSE(r.contains({0.1, 0.5}));
    EXPECT_FALSE(r.contains({0.9, 0.5}));
}

TEST(TfRegionGeometry, PentagramCentreIsOutsideUnderEvenOdd) {
    const TfRegion r = lasso(tftest::pentagram());
    EXPECT_FALSE(r.contains({0.5, 0.45})); // winding number 2
    EXPECT_TRUE(r.contains({0.5, 0.85}));  // top arm
    EXPECT_TRUE(r.contains({0.1, 0.6}));   // left arm
    EXPECT_TRUE(r.contains({0.25, 0.1}));  // bottom-left arm
    EXPECT_FALSE(r.contains({0.5, 0.05})); // between the two bottom arms
}

// ---- validation -----------------------------------------------------------------------------

void expectRejected(const TfRegion& r, const std::string& fragment) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}));
    const TransferFunction before = tf;
    const Revision c = tf.colorRevision(), m = tf.materialRevision(), t = tf.transitionRevision();
    try {
        tf.addRegion(r);
        ADD_FAILURE() << "addRegion accepted a region that should fail with '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
    EXPECT_THROW(tf.setRegion(0, r), std::invalid_argument);
    EXPECT_EQ(tf, before); // nothing half-applied
    EXPECT_EQ(tf.colorRevision(), c);
    EXPECT_EQ(tf.materialRevision(), m);
    EXPECT_EQ(tf.transitionRevision(), t);
}

TEST(TfValidation, DegenerateRectangles) {
    expectRejected(rect({0.5, 0.2}, {0.4, 0.6}), "min < max");  // min > max
    expectRejected(rect({0.4, 0.2}, {0.4, 0.6}), "min < max");  // zero width
    expectRejected(rect({0.1, 0.6}, {0.4, 0.6}), "min < max");  // zero height
    expectRejected(rect({std::nan(""), 0.2}, {0.4, 0.6}), "finite");
    expectRejected(rect({0.1, 0.2}, {std::numeric_limits<double>::infinity(), 0.6}), "finite");
}

TEST(TfValidation, DegeneratePolygons) {
    expectRejected(lasso({{0.1, 0.1}, {0.5, 0.5}}), "at least 3");
    expectRejected(lasso({}), "at least 3");
    expectRejected(lasso({{0.1, 0.1}, {0.3, 0.3}, {0.6, 0.6}}), "no area"); // collinear
    expectRejected(lasso({{0.1, 0.1}, {0.1, 0.1}, {0.1, 0.1}}), "no area");
    expectRejected(lasso({{0.1, 0.1}, {0.5, std::nan("")}, {0.6, 0.2}}), "vertex 1");
    // Out and back along the same edges, and a triangle traced twice: under even-odd every
    // point is crossed an even number of times (the shoelace area of the latter is 2A ≠ 0).
    expectRejected(lasso({{0.1, 0.1}, {0.6, 0.1}, {0.3, 0.5}, {0.6, 0.1}}), "no area");
    expectRejected(lasso({{0.1, 0.1}, {0.6, 0.1}, {0.3, 0.5}, {0.1, 0.1}, {0.6, 0.1}, {0.3, 0.5}}), "no area");
}

TEST(TfValidation, SelfIntersectingPolygonsWithAreaAreAccepted) {
    TransferFunction tf;
    EXPECT_NO_THROW(tf.addRegion(lasso(tftest::bowTie()))); // signed area 0, yet two wedges
    EXPECT_NO_THROW(tf.addRegion(lasso(tftest::pentagram())));
    EXPECT_NO_THROW(tf.addRegion(lasso(tftest::hourglass())));
    EXPECT_NO_THROW(tf.addRegion(lasso({{-0.5, -0.5}, {1.5, -0.5}, {0.5, 1.5}}))); // beyond [0,1]
    EXPECT_NO_THROW(tf.addRegion(rect({-1.0, 0.5}, {2.0, 3.0})));
    EXPECT_EQ(tf.regionCount(), 5);
}

TEST(TfValidation, ColoursAndGlobalAlpha) {
    expectRejected(rect({0.1, 0.1}, {0.5, 0.5}, {1.2f, 0.f, 0.f, 1.f}), "colour");
    expectRejected(rect({0.1, 0.1}, {0.5, 0.5}, {0.f, 0.f, 0.f, std::nanf("")}), "colour");
    TransferFunction tf;
    tf.addRegion(rect({0.1, 0.1}, {0.5, 0.5}, kRed));
    EXPECT_THROW(tf.setRegionColor(0, {0.f, 0.f, 0.f, -0.5f}), std::invalid_argument);
    EXPECT_EQ(tf.region(0).color, kRed);
    EXPECT_THROW(tf.setGlobalAlpha({true, 1.5f}), std::invalid_argument);
    EXPECT_THROW(tf.setGlobalAlpha({true, std::nanf("")}), std::invalid_argument);
    EXPECT_FALSE(tf.globalAlpha().enabled);
}

TEST(TfValidation, IndexErrors) {
    TransferFunction tf;
    tf.addRegion(rect({0.1, 0.1}, {0.5, 0.5}));
    EXPECT_THROW(tf.setRegion(1, rect({0.1, 0.1}, {0.5, 0.5})), std::out_of_range);
    EXPECT_THROW(tf.setRegionColor(-1, kRed), std::out_of_range);
    EXPECT_THROW(tf.setRegionGradient(1, AlphaGradient{}), std::out_of_range);
    EXPECT_THROW(tf.removeRegion(1), std::out_of_range);
    EXPECT_THROW((void)tf.regionAlphaAt(1, {0.2, 0.2}), std::out_of_range);
    EXPECT_THROW(tf.setTransition(2, 0, kRed), std::out_of_range);
    EXPECT_THROW(tf.setTransitions(MaterialTransitionTable(2)), std::invalid_argument);
    EXPECT_THROW(tf.setTransitions(MaterialTransitionTable(0)), std::invalid_argument);
    EXPECT_NO_THROW(tf.setTransitions(MaterialTransitionTable(1)));
}

TEST(TfValidation, Accepts255RegionsAndRejectsThe256th) {
    TransferFunction tf;
    for (int i = 0; i < 255; ++i) EXPECT_EQ(tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5})), i);
    EXPECT_EQ(tf.regionCount(), 255);
    EXPECT_EQ(tf.transitions().materials(), 255);
    EXPECT_EQ(tf.materialAt({0.25, 0.25}), 255);
    EXPECT_THROW(tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5})), std::invalid_argument);
    EXPECT_EQ(tf.regionCount(), 255);
    EXPECT_EQ(tf.transitions().materials(), 255);
}

// ---- materials and colour -------------------------------------------------------------------

TEST(MaterialAssignment, LastContainingRegionWins) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, kRed));
    tf.addRegion(rect({0.4, 0.4}, {1.0, 1.0}, kBlue));
    EXPECT_EQ(tf.materialAt({0.2, 0.2}), 1);
    EXPECT_EQ(tf.materialAt({0.5, 0.5}), 2);
    EXPECT_EQ(tf.materialAt({0.8, 0.8}), 2);
    EXPECT_EQ(tf.materialAt({0.9, 0.1}), 0); // air
}

TEST(MaterialAssignment, RemovingARegionShiftsLaterIds) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.3, 0.3}));
    tf.addRegion(rect({0.35, 0.0}, {0.65, 0.3}));
    tf.addRegion(rect({0.7, 0.0}, {1.0, 0.3}));
    tf.removeRegion(1);
    EXPECT_EQ(tf.materialAt({0.1, 0.1}), 1);
    EXPECT_EQ(tf.materialAt({0.5, 0.1}), 0);
    EXPECT_EQ(tf.materialAt({0.8, 0.1}), 2);
}

TEST(TfColor, SingleRegionKeepsItsColour) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, kRed));
    expectRgba(tf.colorAt({0.2, 0.2}), kRed);
    EXPECT_EQ(tf.colorAt({0.9, 0.9}), Rgba{});
}

TEST(TfColor, OverlapsCompositeSourceOverInListOrder) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, kRed));
    tf.addRegion(rect({0.4, 0.4}, {1.0, 1.0}, kBlue));
    // a = 0.5 + 0.5·0.5 = 0.75; r = 1·0.5·0.5/0.75 = 1/3; b = 1·0.5/0.75 = 2/3 (blue on top)
    expectRgba(tf.colorAt({0.5, 0.5}), {1.f / 3.f, 0.f, 2.f / 3.f, 0.75f});
    // green (0.25) on top: a = 0.25 + 0.75·0.75 = 0.8125; r = (1/3)·0.5625/0.8125,
    // g = 0.25/0.8125, b = (2/3)·0.5625/0.8125
    tf.addRegion(rect({0.45, 0.45}, {0.55, 0.55}, kGreen));
    expectRgba(tf.colorAt({0.5, 0.5}), {0.1875f / 0.8125f, 0.25f / 0.8125f, 0.375f / 0.8125f, 0.8125f});

    TransferFunction swapped;
    swapped.addRegion(rect({0.4, 0.4}, {1.0, 1.0}, kBlue));
    swapped.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, kRed));
    expectRgba(swapped.colorAt({0.5, 0.5}), {2.f / 3.f, 0.f, 1.f / 3.f, 0.75f});
}

TEST(TfColor, TransparentRegionLeavesTheColourBelow) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, kRed));
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, {0.f, 1.f, 0.f, 0.f}));
    expectRgba(tf.colorAt({0.3, 0.3}), kRed);
    TransferFunction clear;
    clear.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, {0.f, 1.f, 0.f, 0.f}));
    EXPECT_EQ(clear.colorAt({0.3, 0.3}), Rgba{}); // nothing visible: no stray colour either
}

// docs/decisions.md D17: the reference drew global alpha with the gradient-less pixmap and painted it over
// the colour. Here it replaces the region's alpha and the gradient still shapes it.
TEST(TfGlobalAlpha, ReplacesAlphaButKeepsTheGradient) {
    TransferFunction tf;
    TfRegion r = rect({0.0, 0.0}, {1.0, 1.0}, {0.2f, 0.4f, 0.6f, 0.2f});
    r.gradient.enabled = true; // band along x
    tf.addRegion(r);
    tf.setGlobalAlpha({true, 0.8f});
    constexpr double kBandQuarter = 0.10199261737871136;
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.5, 0.3}), 0.8, 1e-6);
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.75, 0.3}), 0.8 * kBandQuarter, 1e-6);
    // Colour unchanged (not blended with anything), alpha = global × gradient.
    expectRgba(tf.colorAt({0.75, 0.3}), {0.2f, 0.4f, 0.6f, float(0.8 * kBandQuarter)});
    tf.setGlobalAlpha({false, 0.8f});
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.75, 0.3}), 0.2 * kBandQuarter, 1e-6);
}

TEST(TfGlobalAlpha, AppliesToEveryOverlappingRegion) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.6, 0.6}, {1.f, 0.f, 0.f, 0.9f}));
    tf.addRegion(rect({0.4, 0.4}, {1.0, 1.0}, {0.f, 0.f, 1.f, 0.1f}));
    tf.setGlobalAlpha({true, 0.5f});
    expectRgba(tf.colorAt({0.5, 0.5}), {1.f / 3.f, 0.f, 2.f / 3.f, 0.75f}); // as with 0.5 each
}

// ---- transitions and re-indexing ------------------------------------------------------------

Rgba tag(int from, int to) { return {float(from) / 10.f, float(to) / 10.f, 0.75f, 0.5f}; }

TEST(TransitionReindex, DeletingRegion2MovesRowsAndColumns) {
    TransferFunction tf;
    for (int i = 0; i < 3; ++i) tf.addRegion(rect({0.1 * i, 0.0}, {0.1 * i + 0.05, 0.5}));
    ASSERT_EQ(tf.transitions().order(), 4);
    constexpr int cells[][2] = {{1, 3}, {3, 1}, {2, 3}, {3, 2}, {1, 2}, {2, 1}, {3, 3}, {2, 2}, {0, 3}, {3, 0}};
    for (const auto& c : cells) tf.setTransition(c[0], c[1], tag(c[0], c[1]));
    tf.removeRegion(1); // material 2
    const MaterialTransitionTable& m = tf.transitions();
    ASSERT_EQ(m.order(), 3);
    EXPECT_EQ(m.at(1, 2), tag(1, 3));
    EXPECT_EQ(m.at(2, 1), tag(3, 1));
    EXPECT_EQ(m.at(2, 2), tag(3, 3));
    EXPECT_EQ(m.at(0, 2), tag(0, 3));
    EXPECT_EQ(m.at(2, 0), tag(3, 0));
    EXPECT_EQ(m.at(1, 1), MaterialTransitionTable::kDefaultCell);
    EXPECT_EQ(m.at(0, 1), MaterialTransitionTable::kDefaultCell);
    EXPECT_EQ(m.at(0, 0), MaterialTransitionTable::kDefaultCell);
}

TEST(TransitionReindex, AddingARegionAppendsDefaultsOnly) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}));
    tf.setTransition(0, 1, tag(0, 1));
    tf.setTransition(1, 1, tag(1, 1));
    tf.addRegion(rect({0.5, 0.5}, {1.0, 1.0}));
    EXPECT_EQ(tf.transitions().at(0, 1), tag(0, 1));
    EXPECT_EQ(tf.transitions().at(1, 1), tag(1, 1));
    EXPECT_EQ(tf.transitions().at(2, 1), MaterialTransitionTable::kDefaultCell);
    EXPECT_EQ(tf.transitions().at(1, 2), MaterialTransitionTable::kDefaultCell);
}

// ---- regions and materials linked --------------------------------------------------------------

TfRegion colored(glm::dvec2 lo, glm::dvec2 hi, Rgba c) {
    TfRegion r = rect(lo, hi);
    r.color = c;
    return r;
}

TEST(LinkedTransitions, ANewRegionsCellsAreVisibleInItsColour) {
    TransferFunction tf;
    const Rgba red{0.9f, 0.1f, 0.1f, 0.3f}, blue{0.1f, 0.2f, 0.9f, 0.5f};
    tf.addRegion(colored({0.0, 0.0}, {0.4, 0.4}, red));
    tf.linkNewRegionCells(tf.regionCount() - 1);
    tf.addRegion(colored({0.5, 0.5}, {0.9, 0.9}, blue));
    tf.linkNewRegionCells(tf.regionCount() - 1);
    const MaterialTransitionTable& t = tf.transitions();
    // Expected values written out: the entered region's rgb (the left one for → air).
    expectRgba(t.at(0, 2), {0.1f, 0.2f, 0.9f, TransferFunction::kNewSurfaceAlpha});
    expectRgba(t.at(2, 2), {0.1f, 0.2f, 0.9f, TransferFunction::kNewInteriorAlpha});
    expectRgba(t.at(1, 2), {0.1f, 0.2f, 0.9f, TransferFunction::kNewInterfaceAlpha});
    expectRgba(t.at(2, 1), {0.9f, 0.1f, 0.1f, TransferFunction::kNewInterfaceAlpha});
    expectRgba(t.at(2, 0), {0.1f, 0.2f, 0.9f, TransferFunction::kNewExitAlpha});
    EXPECT_GT(t.at(0, 1).a, 0.f); // the surface from air is visible
    EXPECT_GT(t.at(1, 2).a, 0.f);
    for (int f = 0; f < 3; ++f)
        for (int to = 0; to < 3; ++to) EXPECT_FALSE(tf.transitionIsCustom(f, to)) << f << "," << to;
}

TEST(LinkedTransitions, AColourChangeUpdatesLinkedCellsOnly) {
    TransferFunction tf;
    tf.addRegion(colored({0.0, 0.0}, {0.4, 0.4}, {0.9f, 0.1f, 0.1f, 0.3f}));
    tf.linkNewRegionCells(tf.regionCount() - 1);
    tf.addRegion(colored({0.5, 0.5}, {0.9, 0.9}, {0.1f, 0.2f, 0.9f, 0.5f}));
    tf.linkNewRegionCells(tf.regionCount() - 1);
    tf.setTransition(1, 2, {0.f, 1.f, 0.f, 0.7f}); // by hand: custom
    tf.setTransition(0, 2, {0.1f, 0.2f, 0.9f, 0.25f}); // alpha only: still linked
    EXPECT_TRUE(tf.transitionIsCustom(1, 2));
    EXPECT_FALSE(tf.transitionIsCustom(0, 2));
    const Revision before = tf.transitionRevision();
    tf.setRegionColor(1, {1.f, 1.f, 0.f, 0.5f});
    EXPECT_NE(tf.transitionRevision(), before);
    const MaterialTransitionTable& t = tf.transitions();
    expectRgba(t.at(0, 2), {1.f, 1.f, 0.f, 0.25f});                             // alpha kept
    expectRgba(t.at(2, 2), {1.f, 1.f, 0.f, TransferFunction::kNewInteriorAlpha});
    expectRgba(t.at(2, 0), {1.f, 1.f, 0.f, TransferFunction::kNewExitAlpha});
    expectRgba(t.at(1, 2), {0.f, 1.f, 0.f, 0.7f});                               // custom: untouched
    expectRgba(t.at(2, 1), {0.9f, 0.1f, 0.1f, TransferFunction::kNewInterfaceAlpha}); // follows region 1
    expectRgba(t.at(0, 1), {0.9f, 0.1f, 0.1f, TransferFunction::kNewSurfaceAlpha});
    // setRegion with a new colour does the same; a reset makes the custom cell follow again.
    TfRegion r = tf.region(1);
    r.color = {0.f, 0.f, 0.f, 1.f};
    tf.setRegion(1, r);
    expectRgba(t.at(0, 2), {0.f, 0.f, 0.f, 0.25f});
    tf.resetTransition(1, 2);
    EXPECT_FALSE(tf.transitionIsCustom(1, 2));
    expectRgba(t.at(1, 2), {0.f, 0.f, 0.f, 0.7f});
}

TEST(LinkedTransitions, AMatrixLoadedFromOldFilesKeepsItsLook) {
    // A loaded matrix: cells of another rgb than their region's are custom and keep their look
    // when the region is recoloured; cells never set stay the transparent grey default.
    TransferFunction tf;
    tf.addRegion(colored({0.0, 0.0}, {0.4, 0.4}, {0.9f, 0.1f, 0.1f, 0.3f}));
    tf.linkNewRegionCells(tf.regionCount() - 1);
    MaterialTransitionTable old(1);
    old.set(0, 1, {0.5f, 0.5f, 0.5f, 0.8f});
    tf.setTransitions(old);
    old.set(1, 1, {0.9f, 0.1f, 0.1f, 0.05f}); // the region's rgb: linked
    tf.setTransitions(old);
    EXPECT_TRUE(tf.transitionIsCustom(0, 1));
    EXPECT_FALSE(tf.transitionIsCustom(1, 1));
    EXPECT_FALSE(tf.transitionIsCustom(1, 0)); // never set: not custom, and not rewritten below
    tf.setRegionColor(0, {0.f, 0.f, 1.f, 0.3f});
    expectRgba(tf.transitions().at(0, 1), {0.5f, 0.5f, 0.5f, 0.8f});
    expectRgba(tf.transitions().at(1, 1), {0.f, 0.f, 1.f, 0.05f});
    EXPECT_EQ(tf.transitions().at(1, 0), MaterialTransitionTable::kDefaultCell);
}

// ---- revisions ------------------------------------------------------------------------------

struct Revs {
    Revision c, m, t;
};
Revs revs(const TransferFunction& tf) { return {tf.colorRevision(), tf.materialRevision(), tf.transitionRevision()}; }

TEST(TfRevision, ColourEditChangesOnlyTheColourRevision) {
    // A region whose cells are all the transparent default (custom): the matrix stays.
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    const Revs a = revs(tf);
    tf.setRegionColor(0, kBlue);
    const Revs b = revs(tf);
    EXPECT_GT(b.c, a.c);
    EXPECT_EQ(b.m, a.m);
    EXPECT_EQ(b.t, a.t);
}

TEST(TfRevision, ColourEditChangesTheColourRevisionAndLinkedCells) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    tf.linkNewRegionCells(0);
    const Revs a = revs(tf);
    tf.setRegionColor(0, kBlue);
    const Revs b = revs(tf);
    EXPECT_GT(b.c, a.c);
    EXPECT_EQ(b.m, a.m);
    EXPECT_GT(b.t, a.t); // the region's linked matrix cells took its colour
    // With every cell of the region custom, the matrix (and its revision) stays.
    for (const auto& [f, t] : {std::pair{0, 1}, {1, 1}, {1, 0}}) tf.setTransition(f, t, {0.3f, 0.3f, 0.3f, 0.5f});
    const Revs c = revs(tf);
    tf.setRegionColor(0, kRed);
    EXPECT_EQ(revs(tf).t, c.t);
}

TEST(TfRevision, GradientAndGlobalAlphaChangeOnlyTheColourRevision) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    Revs a = revs(tf);
    AlphaGradient g;
    g.enabled = true;
    tf.setRegionGradient(0, g);
    Revs b = revs(tf);
    EXPECT_GT(b.c, a.c);
    EXPECT_EQ(b.m, a.m);
    EXPECT_EQ(b.t, a.t);
    tf.setGlobalAlpha({true, 0.3f});
    a = revs(tf);
    EXPECT_GT(a.c, b.c);
    EXPECT_EQ(a.m, b.m);
    EXPECT_EQ(a.t, b.t);
    // setRegion with only a new colour is a colour edit too.
    TfRegion r = tf.region(0);
    r.color = kGreen;
    tf.setRegion(0, r);
    b = revs(tf);
    EXPECT_GT(b.c, a.c);
    EXPECT_EQ(b.m, a.m);
}

TEST(TfRevision, GeometryChangesColourAndMaterial) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    const Revs a = revs(tf);
    tf.setRegion(0, rect({0.1, 0.0}, {0.5, 0.5}, kRed));
    const Revs b = revs(tf);
    EXPECT_GT(b.c, a.c);
    EXPECT_GT(b.m, a.m);
    EXPECT_EQ(b.t, a.t);
}

TEST(TfRevision, TransitionEditChangesOnlyTheTransitionRevision) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    const Revs a = revs(tf);
    tf.setTransition(1, 0, kBlue);
    const Revs b = revs(tf);
    EXPECT_EQ(b.c, a.c);
    EXPECT_EQ(b.m, a.m);
    EXPECT_GT(b.t, a.t);
    MaterialTransitionTable t(1);
    t.set(0, 1, kGreen);
    tf.setTransitions(t);
    EXPECT_GT(tf.transitionRevision(), b.t);
    EXPECT_EQ(tf.transitions(), t);
}

TEST(TfRevision, AddAndRemoveChangeAllThree) {
    TransferFunction tf;
    Revs a = revs(tf);
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    Revs b = revs(tf);
    EXPECT_GT(b.c, a.c);
    EXPECT_GT(b.m, a.m);
    EXPECT_GT(b.t, a.t);
    tf.removeRegion(0);
    a = revs(tf);
    EXPECT_GT(a.c, b.c);
    EXPECT_GT(a.m, b.m);
    EXPECT_GT(a.t, b.t);
}

TEST(TfRevision, SettingAnEqualValueKeepsRevisions) {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.5, 0.5}, kRed));
    const Revs a = revs(tf);
    tf.setRegionColor(0, kRed);
    tf.setRegion(0, tf.region(0));
    tf.setTransition(0, 0, tf.transitions().at(0, 0));
    tf.setGlobalAlpha(tf.globalAlpha());
    const Revs b = revs(tf);
    EXPECT_EQ(b.c, a.c);
    EXPECT_EQ(b.m, a.m);
    EXPECT_EQ(b.t, a.t);
}

} // namespace
} // namespace mvr
