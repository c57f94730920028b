// material-surfacenets as a mode: the surface table's rebuild rule (build counts), the rays'
// interface events against hand-computed answers (two touching voxels, clip faces), the
// three-material corner where material-mc falls back to its majority material and
// material-surfacenets keeps all three interfaces, the GL limit error, and GL = oracle on these
// scenes. The phantom cases of the GL-vs-oracle comparison are in MaterialOracleTest.cpp.
#include "GlTestContext.h"
#include "MaterialTestUtil.h"

#include "core/Error.h"
#include "core/MarchingCubesTables.h"
#include "render/MaterialReference.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>
#include <string>

namespace mvr {
namespace {

using test::GlContextTest;
using test::labelsWhere;
using test::Counts;
using test::changed;



// Every crossing visible and translucent (ERT never ends a ray early); interiors clear.
void translucentTransitions(TransferFunction& tf) {
    const int m = tf.regionCount();
    for (int from = 0; from <= m; ++from)
        for (int to = 0; to <= m; ++to)
            tf.setTransition(from, to,
                             from == to ? Rgba{0, 0, 0, 0}
                                        : Rgba{0.2f + 0.15f * float(to), 0.9f - 0.2f * float(from), 0.5f, 0.25f});
}

Camera lookAt(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up, double fov) {
    Camera c;
    c.eye = eye;
    c.target = target;
    c.up = up;
    c.fovYDeg = fov;
    return c;
}

void expectGlMatchesOracle(HeadlessContext& ctx, const Scene& s, const Camera& cam, int w, int h) {
    Renderer r(ctx.limits());
    r.render(s, cam, w, h);
    const std::vector<float> gl = r.readFloat();
    const test::FloatDiff d = test::compareFloat(gl, ReferenceRenderer(s).render(cam, w, h), w, h, 2.0 / 255.0);
    EXPECT_EQ(d.nonFinite, 0u);
    EXPECT_LE(d.fractionOver, 0.001) << renderModeName(s.settings.mode) << ": max " << d.maxDiff * 255 << " at "
                                     << d.worst;
    EXPECT_GT(test::colorSum(gl), 0.1);
}

using SurfaceNetsMode = GlContextTest;

TEST_P(SurfaceNetsMode, OnlyAMaterialAssignmentChangeRebuildsTheSurface) {
    static const auto ph = test::sharedPhantom(20);
    Scene s = test::phantomScene(*ph);
    s.settings.mode = RenderMode::MaterialSurfaceNets;
    const Camera cam = test::orbitCamera(20, 30, 20, 2.0);
    Renderer r(context().limits());
    r.render(s, cam, 32, 24);
    Counts before = r.buildCounts();
    EXPECT_EQ(before.at("surface-net"), 1);
    // Transition-matrix colour edit and a camera move: the transition texture only.
    s.tf.setTransition(0, 2, {0.1f, 0.9f, 0.1f, 1.f});
    r.render(s, test::orbitCamera(20, 80, -10, 1.5), 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"transitions", 1}}));
    before = r.buildCounts();
    // Region colour edit: no material table (the matrix cells that follow the region's colour,
    // docs/decisions.md K4, may rebuild the transition texture, nothing else).
    Rgba c = s.tf.region(1).color;
    c.g = 1.f - c.g;
    s.tf.setRegionColor(1, c);
    r.render(s, cam, 32, 24);
    Counts colourEdit = changed(before, r.buildCounts());
    colourEdit.erase("transitions");
    EXPECT_EQ(colourEdit, Counts{});
    before = r.buildCounts();
    // Region geometry edit (a new material assignment): the IDs, the material volume, the surface.
    TfRegion g = s.tf.region(1);
    g.rectMax.x = std::min(1.0, g.rectMax.x + 0.05);
    s.tf.setRegion(1, g);
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()),
              (Counts{{"material-ids", 1}, {"material-volume", 1}, {"surface-net", 1}}));
    before = r.buildCounts();
    // Its own setting and clutter removal (which changes the IDs it is built from) rebuild it.
    s.settings.surfaceNetsSmoothing = 2;
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"surface-net", 1}}));
    before = r.buildCounts();
    s.settings.clutterRemoval = true;
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"material-volume-clean", 1}, {"surface-net", 1}}));
    before = r.buildCounts();
    // Shading, step size and a mode round trip: nothing of it.
    s.settings.shading = true;
    s.settings.stepSize = 0.25;
    r.render(s, cam, 32, 24);
    s.settings.mode = RenderMode::MaterialMC;
    r.render(s, cam, 32, 24);
    s.settings.mode = RenderMode::MaterialSurfaceNets;
    r.render(s, cam, 32, 24);
    EXPECT_EQ(changed(before, r.buildCounts()), (Counts{{"mc-tables", 1}}));
    EXPECT_GT(test::colorSum(r.readFloat()), 1.0);
}

// A ray along x through two touching voxels (materials 1 and 2) in air: air → 1 → 2 → air,
// the 1|2 crossing on the shared face x = 2 with normal −x.
TEST_P(SurfaceNetsMode, TwoTouchingVoxelsGiveThreeInterfaces) {
    const VolumeSize vs{4, 3, 3};
    Scene s = test::labelScene(vs, labelsWhere(vs, [](int x, int y, int z) {
                                   if (y != 1 || z != 1) return 0;
                                   return x == 1 ? 1 : (x == 2 ? 2 : 0);
                               }),
                               2);
    translucentTransitions(s.tf);
    s.settings.mode = RenderMode::MaterialSurfaceNets;
    s.settings.surfaceNetsSmoothing = 0;
    const Camera cam = lookAt({-10, 1.5, 1.5}, {2, 1.5, 1.5}, {0, 1, 0}, 20);
    const MaterialReference oracle(s);
    const auto ev = oracle.crossings(cam, 16, 16, 33, 33); // the centre pixel: the axis y = z = 1.5
    ASSERT_EQ(ev.size(), 3u);
    EXPECT_EQ(std::make_pair(ev[0].from, ev[0].to), std::make_pair(0, 1));
    EXPECT_EQ(std::make_pair(ev[1].from, ev[1].to), std::make_pair(1, 2));
    EXPECT_EQ(std::make_pair(ev[2].from, ev[2].to), std::make_pair(2, 0));
    EXPECT_NEAR(ev[1].pos.x, 2.0, 1e-5);
    EXPECT_NEAR(ev[1].normal.x, -1.0, 1e-3);
    // The outer faces: the mean of the crossings puts them at x = 4/3 and 8/3 on this axis.
    EXPECT_NEAR(ev[0].pos.x, 4.0 / 3.0, 1e-5);
    EXPECT_NEAR(ev[2].pos.x, 8.0 / 3.0, 1e-5);
    s.settings.shading = true;
    expectGlMatchesOracle(context(), s, lookAt({-6, 4, 5}, {2, 1.5, 1.5}, {0, 1, 0}, 30), 48, 40);
}

// A clip box through a solid block: the ray starts on the clip face in the block's material
// (crossing out of air there, with the face normal), like material-mc.
TEST_P(SurfaceNetsMode, ClipFacesShowTheCutMaterial) {
    const VolumeSize vs{10, 10, 10};
    Scene s = test::labelScene(vs, labelsWhere(vs, [](int x, int y, int z) {
                                   return x >= 2 && x < 8 && y >= 2 && y < 8 && z >= 2 && z < 8 ? 1 : 0;
                               }),
                               1);
    translucentTransitions(s.tf);
    s.settings.mode = RenderMode::MaterialSurfaceNets;
    s.settings.clipMin = {0.0, 0.0, 0.0};
    s.settings.clipMax = {1.0, 1.0, 0.55}; // z ≤ 5.5 cuts the block
    const Camera cam = lookAt({5, 5, 30}, {5, 5, 0}, {0, 1, 0}, 10);
    const auto ev = MaterialReference(s).crossings(cam, 16, 16, 33, 33);
    ASSERT_GE(ev.size(), 2u);
    EXPECT_EQ(std::make_pair(ev[0].from, ev[0].to), std::make_pair(0, 1));
    EXPECT_NEAR(ev[0].pos.z, 5.5, 1e-4);
    EXPECT_NEAR(ev[0].normal.z, 1.0, 1e-9);
    EXPECT_EQ(ev[1].to, 0); // out through the block's bottom face
    EXPECT_LT(ev[1].pos.z, 2.5);
    s.settings.shading = true;
    expectGlMatchesOracle(context(), s, lookAt({-8, 14, 22}, {5, 5, 3}, {0, 1, 0}, 35), 48, 40);
}

// Three materials meet along the line x = y = 4 (1: x < 4, y < 4; 2: x < 4, y ≥ 4; 3: x ≥ 4). In
// the dual cubes on that line material-mc classifies corners against the ray's material and
// crosses into the majority of the others (3 for a ray in 1 or 2), so no 1|2 interface is ever
// drawn there; material-surfacenets crosses every quad into its own far-side material and keeps
// all three.
TEST_P(SurfaceNetsMode, ThreeMaterialCornerKeepsAllThreeInterfaces) {
    const VolumeSize vs{8, 8, 8};
    Scene s = test::labelScene(vs, labelsWhere(vs, [](int x, int y, int) { return x < 4 ? (y < 4 ? 1 : 2) : 3; }), 3);
    translucentTransitions(s.tf);
    // Rays along +y through the junction at heights z ∈ [3, 5], x ∈ [2.2, 5.8].
    const Camera cam = lookAt({4, -30, 4}, {4, 4, 4}, {0, 0, 1}, 6);
    auto junctionPairs = [&](RenderMode m) {
        Scene sm = s;
        sm.settings.mode = m;
        const MaterialReference oracle(sm);
        std::set<std::pair<int, int>> pairs;
        for (int py = 0; py < 32; ++py)
            for (int px = 0; px < 32; ++px)
                for (const MaterialCrossing& c : oracle.crossings(cam, px, py, 32, 32))
                    if (c.pos.x > 3.5 && c.pos.x < 4.5 && c.pos.y > 3.5 && c.pos.y < 4.5)
                        pairs.insert({std::min(c.from, c.to), std::max(c.from, c.to)});
        return pairs;
    };
    const auto sn = junctionPairs(RenderMode::MaterialSurfaceNets);
    const auto mc = junctionPairs(RenderMode::MaterialMC);
    EXPECT_EQ(sn, (std::set<std::pair<int, int>>{{1, 2}, {1, 3}, {2, 3}}));
    EXPECT_EQ(mc.count({1, 2}), 0u) << "material-mc is expected to fall back to the majority material";
    EXPECT_EQ(mc.count({1, 3}), 1u);
    // material-mc's rule in such a cell (corners 1, 2, 3, 3 twice): a ray in 1 or 2 enters 3.
    const std::array<int, 8> corners{1, 3, 3, 2, 1, 3, 3, 2};
    EXPECT_EQ(material::majorityOther(corners, 1), 3);
    EXPECT_EQ(material::majorityOther(corners, 2), 3);
    for (RenderMode m : {RenderMode::MaterialSurfaceNets, RenderMode::MaterialMC}) {
        Scene sm = s;
        sm.settings.mode = m;
        sm.settings.shading = true;
        expectGlMatchesOracle(context(), sm, test::orbitCamera(8, 35, 25, 2.0), 48, 40);
    }
}

TEST_P(SurfaceNetsMode, AVolumeBeyondTheTextureLimitIsAClearError) {
    const std::int64_t max3D = context().limits().max3DTextureSize;
    ASSERT_GT(max3D, 0);
    const VolumeSize vs{int(max3D), 1, 1};
    Scene s = test::labelScene(vs, labelsWhere(vs, [](int x, int, int) { return x % 2; }), 1);
    s.settings.mode = RenderMode::MaterialSurfaceNets;
    Renderer r(context().limits());
    try {
        r.render(s, lookAt({-5, 0.5, 0.5}, {1, 0.5, 0.5}, {0, 1, 0}, 30), 8, 8);
        ADD_FAILURE() << "no error for a " << max3D << "-voxel axis";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("GL_MAX_3D_TEXTURE_SIZE"), std::string::npos) << e.what();
    }
    // The renderer recovers: a small volume renders afterwards.
    const VolumeSize small{4, 4, 4};
    Scene t = test::labelScene(small, labelsWhere(small, [](int x, int, int) { return x < 2 ? 1 : 0; }), 1);
    translucentTransitions(t.tf);
    t.settings.mode = RenderMode::MaterialSurfaceNets;
    r.render(t, test::orbitCamera(4, 30, 20, 2.0), 16, 16);
    EXPECT_GT(test::colorSum(r.readFloat()), 0.1);
}

MVR_INSTANTIATE_FOR_BACKENDS(SurfaceNetsMode);

} // namespace
} // namespace mvr
