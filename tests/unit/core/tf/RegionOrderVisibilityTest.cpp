// Hidden regions and region order (the editor's region list: hide, solo, reorder). The oracle is
// written out here: the last shown region whose shape holds the point decides the material, and
// the colour is every shown region holding it composited in list order.
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "core/TransferFunction.h"
#include "core/tf/TfTestUtil.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

using namespace mvr;
using tftest::rect;

namespace {

// Three overlapping rectangles: A [0.1,0.6]², B [0.4,0.9]², C [0.5,0.7]×[0.0,1.0].
TransferFunction threeRegions() {
    TransferFunction tf;
    tf.addRegion(rect({0.1, 0.1}, {0.6, 0.6}, {1.f, 0.f, 0.f, 0.5f}, "A"));
    tf.addRegion(rect({0.4, 0.4}, {0.9, 0.9}, {0.f, 1.f, 0.f, 0.5f}, "B"));
    tf.addRegion(rect({0.5, 0.0}, {0.7, 1.0}, {0.f, 0.f, 1.f, 0.5f}, "C"));
    return tf;
}

bool insideRect(const TfRegion& r, double u, double v) {
    return u >= r.rectMin.x && u <= r.rectMax.x && v >= r.rectMin.y && v <= r.rectMax.y;
}

int oracleMaterial(const TransferFunction& tf, double u, double v) {
    int m = 0;
    for (int i = 0; i < tf.regionCount(); ++i)
        if (!tf.region(i).hidden && insideRect(tf.region(i), u, v)) m = i + 1;
    return m;
}

// Every texel of the rasterised material ids and the point queries against the oracle; returns
// the texel count per material so callers can see that the case is not trivial.
std::vector<int> checkMaterials(const TransferFunction& tf) {
    const int size = 64;
    const MaterialIdImage ids = rasterizeMaterialIds(tf, size);
    std::vector<int> counts(std::size_t(tf.regionCount() + 1), 0);
    for (int r = 0; r < size; ++r)
        for (int x = 0; x < size; ++x) {
            const double u = tftest::centre(x, size), v = tftest::centre(r, size);
            const int want = oracleMaterial(tf, u, v);
            EXPECT_EQ(int(ids.at(x, r)), want) << "texel " << x << "," << r;
            EXPECT_EQ(tf.materialAt({u, v}), want) << "point " << u << "," << v;
            ++counts[std::size_t(want)];
        }
    return counts;
}

} // namespace

TEST(RegionVisibility, HiddenRegionClassifiesNothing) {
    TransferFunction tf = threeRegions();
    const std::vector<int> before = checkMaterials(tf);
    ASSERT_GT(before[2], 0);
    const Revision colour = tf.colorRevision(), material = tf.materialRevision();
    tf.setRegionHidden(1, true);
    EXPECT_NE(tf.colorRevision(), colour);     // the renderer re-uploads both tables
    EXPECT_NE(tf.materialRevision(), material);
    const std::vector<int> after = checkMaterials(tf);
    EXPECT_EQ(after[2], 0);                     // B classifies nothing
    EXPECT_GT(after[0], before[0]);             // its voxels fall to air or to A below it
    EXPECT_GT(after[1], before[1]);
    // The colour table: B's green is gone everywhere, A and C are unchanged where B was not.
    const ColorTfImage img = rasterizeColorTf(tf, 64);
    for (const Rgba& c : img.texels) EXPECT_EQ(c.g, 0.f);
    EXPECT_EQ(tf.colorAt({0.8, 0.8}).a, 0.f); // only B was there
    EXPECT_EQ(tf.colorAt({0.2, 0.2}), threeRegions().colorAt({0.2, 0.2}));
    // Showing it again restores the tables exactly.
    tf.setRegionHidden(1, false);
    EXPECT_EQ(rasterizeMaterialIds(tf, 64).texels, rasterizeMaterialIds(threeRegions(), 64).texels);
    EXPECT_EQ(tf, threeRegions());
}

TEST(RegionVisibility, SetRegionWithHiddenBumpsTheRevisions) {
    TransferFunction tf = threeRegions();
    TfRegion r = tf.region(0);
    r.hidden = true;
    const Revision material = tf.materialRevision();
    tf.setRegion(0, r);
    EXPECT_NE(tf.materialRevision(), material);
    EXPECT_TRUE(tf.region(0).hidden);
    EXPECT_THROW(tf.setRegionHidden(3, true), std::out_of_range);
}

TEST(RegionOrder, MoveRegionChangesWhoWinsTheOverlap) {
    TransferFunction tf = threeRegions();
    EXPECT_EQ(tf.materialAt({0.55, 0.5}), 3); // C on top of A and B
    tf.moveRegion(2, 0);                       // C to the bottom: C, A, B
    EXPECT_EQ(tf.region(0).name, "C");
    EXPECT_EQ(tf.region(1).name, "A");
    EXPECT_EQ(tf.region(2).name, "B");
    EXPECT_EQ(tf.materialAt({0.55, 0.5}), 3);  // now B (material 3) wins there
    EXPECT_EQ(tf.materialAt({0.55, 0.2}), 2);  // A over C
    checkMaterials(tf);
    tf.moveRegion(0, 2); // back: A, B, C
    EXPECT_EQ(tf, threeRegions());
    EXPECT_THROW(tf.moveRegion(0, 3), std::out_of_range);
    EXPECT_THROW(tf.moveRegion(-1, 0), std::out_of_range);
}

TEST(RegionOrder, TheMatrixMovesWithItsRegions) {
    TransferFunction tf = threeRegions();
    // A distinct cell everywhere: cell (a, b) = (a/10, b/10, 0.5, 0.25).
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) tf.setTransition(a, b, {float(a) / 10.f, float(b) / 10.f, 0.5f, 0.25f});
    const MaterialTransitionTable before = tf.transitions();
    tf.moveRegion(0, 2); // A, B, C → B, C, A: new id 1 = old 2, 2 = old 3, 3 = old 1
    const int oldId[4] = {0, 2, 3, 1};
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            EXPECT_EQ(tf.transitions().at(a, b), before.at(oldId[a], oldId[b])) << a << "→" << b;
}

TEST(RegionVisibility, SceneJsonKeepsHiddenAndOldScenesStayShown) {
    Scene s = sceneFromJson(
        nlohmann::json::parse(R"({"mvr_scene": 1, "volume": {"file": "v.nrrd"}, "embedding": {"file": "e.npy"}})"),
        "t.json");
    s.tf = threeRegions();
    s.tf.setRegionHidden(2, true);
    const nlohmann::json j = sceneToJson(s);
    const nlohmann::json& regions = j.at("transfer_function").at("regions");
    EXPECT_FALSE(regions[0].contains("hidden")); // shown regions are written as before
    EXPECT_EQ(regions[2].at("hidden"), true);
    const Scene back = sceneFromJson(j, "t.json");
    EXPECT_TRUE(back.tf.region(2).hidden);
    EXPECT_FALSE(back.tf.region(0).hidden);
    nlohmann::json bad = j;
    bad["transfer_function"]["regions"][1]["hidden"] = "yes";
    try {
        (void)sceneFromJson(bad, "t.json");
        FAIL() << "a non-boolean 'hidden' was accepted";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("hidden"), std::string::npos) << e.what();
    }
}
