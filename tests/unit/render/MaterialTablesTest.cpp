// The material modes' on-demand rule (MaterialTables): a transition-matrix colour edit re-uploads
// only the transition texture; a region geometry edit rebuilds the material-ID image and the
// material volume but never the embedding volume; switching between the material modes and back
// rebuilds nothing; the clutter-cleaned volume of material-mc is built only when used.
#include "GlTestContext.h"
#include "MaterialTestUtil.h"

#include "render/Renderer.h"

#include <map>
#include <string>

namespace mvr {
namespace {

using test::GlContextTest;
using test::Counts;
using test::changed;


using MaterialTablesTest = GlContextTest;

TEST_P(MaterialTablesTest, EditsRebuildOnlyTheTablesThatDependOnThem) {
    static const auto ph = test::sharedPhantom(20);
    Scene s = test::phantomScene(*ph);
    s.settings.mode = RenderMode::MaterialEmbedded;
    const Camera cam = test::orbitCamera(20, 30, 20, 2.0);
    Renderer r(context().limits());
    r.render(s, cam, 32, 24);
    Counts before = r.buildCounts();
    EXPECT_EQ(before.at("material-ids"), 1);
    EXPECT_EQ(before.at("material-volume"), 1);
    EXPECT_EQ(before.at("transitions"), 1);
    EXPECT_EQ(before.at("embedding-volume"), 1);

    // Transition colour edit: the transition texture only.
    s.tf.setTransition(0, 2, {0.1f, 0.9f, 0.1f, 1.f});
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"transitions", 1}}));
    before = r.buildCounts();

    // Region colour edit (the colour TF): no material ids or volume; the phantom's cells follow
    // their region's colour (TransferFunction's linked cells), so the transition texture only.
    Rgba c = s.tf.region(1).color;
    c.r = 1.f - c.r;
    s.tf.setRegionColor(1, c);
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"transitions", 1}}));
    before = r.buildCounts();

    // Region geometry edit: the ID image and the material volume, not the embedding volume.
    TfRegion g = s.tf.region(1);
    g.rectMax.x = std::min(1.0, g.rectMax.x + 0.05);
    s.tf.setRegion(1, g);
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"material-ids", 1}, {"material-volume", 1}}));
    before = r.buildCounts();

    // Mode switches reuse everything built; material-mc adds its triangle table once, and its
    // clutter-cleaned volume only with clutter removal on.
    s.settings.mode = RenderMode::MaterialNN;
    r.render(s, cam, 32, 24);
    s.settings.mode = RenderMode::MaterialMC;
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"mc-tables", 1}}));
    before = r.buildCounts();
    s.settings.clutterRemoval = true;
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"material-volume-clean", 1}}));
    before = r.buildCounts();
    s.settings.mode = RenderMode::MaterialEmbedded;
    r.render(s, cam, 32, 24);
    s.settings.mode = RenderMode::MaterialMC;
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), Counts{});
}

TEST_P(MaterialTablesTest, ReleaseGlDropsTheMaterialTablesAndRendersAgain) {
    static const auto ph = test::sharedPhantom(16);
    Scene s = test::phantomScene(*ph);
    s.settings.mode = RenderMode::MaterialMC;
    const Camera cam = test::orbitCamera(16, 30, 20, 2.0);
    Renderer r(context().limits());
    r.render(s, cam, 24, 24);
    const std::vector<float> first = r.readFloat();
    r.releaseGl();
    r.render(s, cam, 24, 24);
    EXPECT_EQ(r.readFloat(), first);
    EXPECT_EQ(r.buildCounts().at("mc-tables"), 2);
    EXPECT_EQ(r.buildCounts().at("transitions"), 2);
}

MVR_INSTANTIATE_FOR_BACKENDS(MaterialTablesTest);

} // namespace
} // namespace mvr
