// The renderer's on-demand rule: an edit rebuilds exactly the GPU tables that depend on it, and
// switching modes back and forth reuses what was built. Also: empty-space skipping never changes
// a pixel (bit-exact float images with it on and off).
#include "GlTestContext.h"
#include "MaterialTestUtil.h"

#include "core/Error.h"
#include "core/Phantom.h"
#include "render/GpuTable.h"
#include "render/Renderer.h"

#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mvr {
namespace {

using test::GlContextTest;
using test::Counts;
using test::changed;

constexpr int kW = 64, kH = 64;

Scene phantomScene(int size = 32, int dims = 4) {
    Phantom ph = makePhantom(PhantomParams{size, dims, 1});
    Scene s;
    s.name = "phantom";
    s.tf = ph.tf;
    s.volume = std::make_shared<Volume>(std::move(ph.volume));
    s.embedding = std::make_shared<Embedding>(std::move(ph.embedding));
    Camera cam;
    cam.target = glm::dvec3(size / 2.0);
    cam.eye = cam.target + glm::dvec3(1.1, 0.8, 1.6) * double(size);
    s.camera = cam;
    return s;
}


int regionIndex(const TransferFunction& tf, PhantomLabel label) {
    for (int i = 0; i < tf.regionCount(); ++i)
        if (tf.region(i).name == phantomLabelName(label)) return i;
    ADD_FAILURE() << "no region named " << phantomLabelName(label);
    return 0;
}

using RendererResourcesTest = GlContextTest;

TEST_P(RendererResourcesTest, ColourEditRebuildsOnlyTheColourTf) {
    Scene s = phantomScene();
    s.settings.mode = RenderMode::Embedded;
    Renderer r(context().limits());
    r.render(s, s.effectiveCamera(), kW, kH);
    const Counts before = r.buildCounts();
    EXPECT_EQ(before.at("color-tf"), 1);
    EXPECT_EQ(before.at("embedding-volume"), 1);
    EXPECT_EQ(before.at("occupancy-embedding"), 1);

    const int i = regionIndex(s.tf, PhantomLabel::Tube);
    Rgba c = s.tf.region(i).color;
    c = {1.f - c.r, 0.5f * c.g, 0.25f + 0.5f * c.b, c.a}; // new rgb, same alpha
    s.tf.setRegionColor(i, c);
    r.render(s, s.effectiveCamera(), kW, kH);
    // Not the embedding volume (TF-independent), not the occupancy (same visible set).
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"color-tf", 1}}));
}

TEST_P(RendererResourcesTest, MakingARegionTransparentRebuildsTheOccupancy) {
    Scene s = phantomScene();
    s.settings.mode = RenderMode::Embedded;
    Renderer r(context().limits());
    const FrameStats first = r.render(s, s.effectiveCamera(), kW, kH);
    const Counts before = r.buildCounts();

    const int i = regionIndex(s.tf, PhantomLabel::Tube);
    Rgba c = s.tf.region(i).color;
    c.a = 0.f;
    s.tf.setRegionColor(i, c);
    const FrameStats second = r.render(s, s.effectiveCamera(), kW, kH);
    const Counts d = changed(before, r.buildCounts());
    EXPECT_EQ(d, (Counts{{"color-tf", 1}, {"occupancy-embedding", 1}}));
    // Fewer visible regions can only empty bricks, never fill them.
    EXPECT_LE(second.occupiedBricks, first.occupiedBricks);
}

TEST_P(RendererResourcesTest, SwitchingModesBackAndForthRebuildsNothing) {
    Scene s = phantomScene();
    Renderer r(context().limits());
    s.settings.mode = RenderMode::NN;
    r.render(s, s.effectiveCamera(), kW, kH);
    s.settings.mode = RenderMode::Embedded;
    r.render(s, s.effectiveCamera(), kW, kH);
    const Counts afterFirstRound = r.buildCounts();
    s.settings.mode = RenderMode::NN;
    r.render(s, s.effectiveCamera(), kW, kH);
    EXPECT_EQ(changed(afterFirstRound, r.buildCounts()), Counts{}) << "nn the second time";
    s.settings.mode = RenderMode::Embedded;
    r.render(s, s.effectiveCamera(), kW, kH);
    EXPECT_EQ(changed(afterFirstRound, r.buildCounts()), Counts{}) << "embedded the second time";
}

class EssBitExactTest : public ::testing::TestWithParam<std::tuple<GlBackend, RenderMode>> {};

// A table whose build fails part-way (after needsBuild recorded the new key: out of memory, a
// texture too large) must not keep serving the previous inputs' texture under the new key.
class FlakyTable : public GpuTable {
public:
    FlakyTable() : GpuTable("flaky") {}
    void update(std::uint64_t input, bool fail) {
        if (!needsBuild({input, 0, 0, 0})) return;
        if (fail) throw std::runtime_error("build failed");
        texture_ = gl::Texture::create2D(GL_RGBA32F, 2, 2);
    }
};

TEST_P(RendererResourcesTest, AFailedTableBuildIsRetriedNotTakenForBuilt) {
    FlakyTable t;
    t.update(1, false);
    ASSERT_TRUE(t.valid());
    EXPECT_THROW(t.update(2, true), std::runtime_error);
    EXPECT_FALSE(t.valid()) << "the texture of input 1 is still there under the key of input 2";
    const int builds = t.builds();
    t.update(2, false); // the next frame builds it
    EXPECT_TRUE(t.valid());
    EXPECT_EQ(t.builds(), builds + 1);
    t.update(2, false); // and then keeps it
    EXPECT_EQ(t.builds(), builds + 1);
}

TEST_P(EssBitExactTest, SkippingOnAndOffGiveIdenticalFloatImages) {
    const auto [backend, mode] = GetParam();
    auto ctx = HeadlessContext::create(backend);
    Scene s = phantomScene(48, 4);
    s.settings.mode = mode;
    Renderer r(ctx->limits());
    s.settings.emptySpaceSkipping = true;
    const FrameStats st = r.render(s, s.effectiveCamera(), kW, kH);
    const std::vector<float> on = r.readFloat();
    // Otherwise the comparison proves nothing: the phantom's masked background must leave bricks empty.
    ASSERT_GT(st.bricks, 0);
    ASSERT_LT(st.occupiedBricks, st.bricks);
    s.settings.emptySpaceSkipping = false;
    r.render(s, s.effectiveCamera(), kW, kH);
    const std::vector<float> off = r.readFloat();
    ASSERT_EQ(on.size(), off.size());
    std::size_t firstDiff = on.size();
    for (std::size_t k = 0; k < on.size() && firstDiff == on.size(); ++k)
        if (std::memcmp(&on[k], &off[k], sizeof(float)) != 0) firstDiff = k;
    EXPECT_EQ(firstDiff, on.size()) << "first differing float at pixel (" << (firstDiff / 4) % kW << ", "
                                    << (firstDiff / 4) / kW << ") channel " << firstDiff % 4 << ": on "
                                    << (firstDiff < on.size() ? on[firstDiff] : 0.f) << " off "
                                    << (firstDiff < on.size() ? off[firstDiff] : 0.f);
}

std::string essName(const ::testing::TestParamInfo<std::tuple<GlBackend, RenderMode>>& info) {
    std::string mode(renderModeName(std::get<1>(info.param)));
    return std::string(std::get<0>(info.param) == GlBackend::OsMesa ? "OsMesa_" : "Egl_") + mode;
}

INSTANTIATE_TEST_SUITE_P(Backends, EssBitExactTest,
                         ::testing::Combine(::testing::ValuesIn(test::testBackends()),
                                            ::testing::Values(RenderMode::Embedded, RenderMode::NN,
                                                              RenderMode::Preclass)),
                         essName);

// The full-data modes build their TF tables in the renderer's one cache: buildCounts() sees them,
// material-full and material-nn share the material tables, and a colour edit in `full` rebuilds
// the colour TF alone (the positions are cached, nothing else is rebuilt).
TEST_P(RendererResourcesTest, FullDataModesShareTheRenderersTables) {
    Scene s = phantomScene(12, 4);
    s.settings.fullData.backend = AnnBackend::Exact;
    s.settings.fullData.threads = 1;
    Renderer r(context().limits());
    const Camera cam = s.effectiveCamera();
    s.settings.mode = RenderMode::MaterialFull;
    r.render(s, cam, 24, 24);
    const Counts afterFull = r.buildCounts();
    EXPECT_EQ(afterFull.at("material-ids"), 1);
    EXPECT_EQ(afterFull.at("transitions"), 1);
    EXPECT_EQ(afterFull.at("material-volume"), 1);
    s.settings.mode = RenderMode::MaterialNN;
    r.render(s, cam, 24, 24);
    EXPECT_EQ(changed(afterFull, r.buildCounts()), Counts{}) << "material-nn rebuilt what material-full built";
    s.settings.mode = RenderMode::Full;
    r.render(s, cam, 24, 24);
    const Counts afterColor = r.buildCounts();
    EXPECT_EQ(changed(afterFull, afterColor), (Counts{{"color-tf", 1}}));
    s.tf.setRegionColor(0, Rgba{0.2f, 0.9f, 0.3f, 0.4f});
    r.render(s, cam, 24, 24);
    EXPECT_EQ(changed(afterColor, r.buildCounts()), (Counts{{"color-tf", 1}}));
}

// A volume whose per-voxel tables exceed the memory budget is refused before any table is built,
// with a message naming the region options and the factor that makes it fit; at that factor it
// renders. 32³ voxels · 16 B = 524288 B against 100000 B: f = 2 (4096 · 16 = 65536 B fits).
TEST_P(RendererResourcesTest, AVolumeOverTheMemoryBudgetNamesTheOptionThatMakesItFit) {
    Scene s = phantomScene(32, 4);
    s.settings.mode = RenderMode::Embedded;
    Renderer r(context().limits());
    r.setMemoryBudget(100000);
    try {
        r.render(s, *s.camera, 16, 16);
        ADD_FAILURE() << "no error for 524288 bytes of tables against a budget of 100000";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("--roi"), std::string::npos) << what;
        EXPECT_NE(what.find("--downsample 2)"), std::string::npos) << what;
        EXPECT_NE(what.find("100000"), std::string::npos) << what;
    }
    EXPECT_EQ(r.buildCounts().at("embedding-volume"), 0);
    VolumeRegion half;
    half.downsample = 2;
    s.volume = std::make_shared<Volume>(extractRegion(*s.volume, half));
    s.embedding = std::make_shared<Embedding>(extractRegion(*s.embedding, VolumeSize{32, 32, 32}, half, "test"));
    s.camera = std::nullopt;
    r.render(s, s.effectiveCamera(), 16, 16);
    EXPECT_GT(test::colorSum(r.readFloat()), 0.01);
}

MVR_INSTANTIATE_FOR_BACKENDS(RendererResourcesTest);

} // namespace
} // namespace mvr
