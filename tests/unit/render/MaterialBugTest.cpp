// One test per reference-plugin bug (docs/decisions.md D11–D13) that mvr's material modes fix,
// each written so that the buggy behaviour fails it, plus the two-step semantics every material
// mode shares (direction matters, 255 materials, clutter removal, clip faces shaded).
#include "GlTestContext.h"
#include "MaterialTestUtil.h"

#include "core/RayGeometry.h"
#include "render/MaterialReference.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

namespace mvr {
namespace {

using test::GlContextTest;
using test::labelsWhere;
using test::labelScene;


// Looking down −z at the centre of the x/y extent from `height` above; with an odd image the
// centre pixel's ray is exactly the axis.
Camera downZ(VolumeSize s, double height) {
    Camera c;
    c.target = {s.x / 2.0, s.y / 2.0, 0.0};
    c.eye = {s.x / 2.0, s.y / 2.0, height};
    return c;
}

struct Frame {
    std::vector<float> rgba;
    int w = 0, h = 0;
    glm::dvec4 at(int x, int y) const {
        const float* p = rgba.data() + 4 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
        return {p[0], p[1], p[2], p[3]};
    }
    glm::dvec4 centre() const { return at(w / 2, h / 2); }
    // The ray's accumulated (premultiplied) colour: images are straight, rgb·a undoes that over
    // the transparent background of prepared().
    glm::dvec4 centreAccumulated() const {
        const glm::dvec4 c = centre();
        return {c.r * c.a, c.g * c.a, c.b * c.a, c.a};
    }
    std::size_t nonFinite() const {
        std::size_t n = 0;
        for (float v : rgba) n += std::isfinite(v) ? 0 : 1;
        return n;
    }
};

Frame renderGl(HeadlessContext& ctx, const Scene& s, const Camera& cam, int w, int h) {
    Renderer r(ctx.limits());
    r.render(s, cam, w, h);
    return {r.readFloat(), w, h};
}

Frame renderOracle(const Scene& s, const Camera& cam, int w, int h) {
    return {ReferenceRenderer(s).render(cam, w, h), w, h};
}

Scene prepared(Scene s, RenderMode mode) {
    s.settings.mode = mode;
    s.settings.background = glm::dvec4(0.0); // the pixel alpha is the ray's own (Frame::centreAccumulated)
    return s;
}

const RenderMode kModes[] = {RenderMode::MaterialNN, RenderMode::MaterialEmbedded, RenderMode::MaterialMC};

using MaterialBugTest = GlContextTest;

// docs/decisions.md D11: the composited voxel's opacity used |newest crossing − oldest window crossing|
// (≈ 4 voxels) with the linear a·d; mvr uses the voxel's own segment with 1 − (1 − a)^len. A slab
// of L voxels of one material seen along its normal gives exactly 1 − (1 − a)^L. The same holds
// for material-mc, whose interior segments run between MC surfaces at the voxel faces, and whose
// interiors count although the surface is transparent (D12).
TEST_P(MaterialBugTest, SlabOpacityIsExactForTheSlabThickness) {
    const VolumeSize vs{9, 9, 12};
    const int L = 6;
    Scene s = labelScene(vs, labelsWhere(vs, [&](int, int, int z) { return z >= 3 && z < 3 + L ? 1 : 0; }), 1);
    const double a = 0.2;
    s.tf.setTransition(0, 1, {1, 0, 0, 0}); // transparent surface: interiors must still count
    s.tf.setTransition(1, 1, {0, 1, 0, float(a)});
    const double expected = 1.0 - std::pow(1.0 - double(float(a)), L);
    for (RenderMode m : {RenderMode::MaterialNN, RenderMode::MaterialMC}) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        const Frame f = renderGl(context(), prepared(s, m), downZ(vs, 40), 33, 33);
        EXPECT_NEAR(f.centre().a, expected, 2e-4);
        EXPECT_NEAR(f.centreAccumulated().g, expected, 2e-4);
        EXPECT_NEAR(f.centreAccumulated().r, 0.0, 1e-6);
    }
    // material-embedded walks the Δ lattice: the slab covers L/Δ samples of Δ each.
    Scene e = prepared(s, RenderMode::MaterialEmbedded);
    e.settings.stepSize = 0.25;
    const Frame f = renderGl(context(), e, downZ(vs, 40), 33, 33);
    EXPECT_NEAR(f.centre().a, expected, 0.05);
}

// docs/decisions.md D11 and D12: the reference's DDA never composited the last two voxels; its 2-D mode
// needed two extra samples; its MC mode dropped the last partial cell. A material in
// the last voxel layer before the exit must show its surface and interior.
TEST_P(MaterialBugTest, LastVoxelsAndLastPartialCellAreComposited) {
    const VolumeSize vs{9, 9, 8};
    Scene s = labelScene(vs, labelsWhere(vs, [](int, int, int z) { return z == 0 ? 1 : 0; }), 1);
    s.tf.setTransition(0, 1, {1, 0, 0, 0.5f});
    s.tf.setTransition(1, 1, {0, 0, 1, 0.3f});
    // Surface once (0.5), then one voxel of interior: 0.5 + 0.5·0.3.
    const double expected = 0.5 + 0.5 * double(0.3f);
    for (RenderMode m : kModes) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        const Frame f = renderGl(context(), prepared(s, m), downZ(vs, 30), 33, 33);
        if (m == RenderMode::MaterialEmbedded) {
            EXPECT_GT(f.centreAccumulated().r, 0.4); // the last samples reach the window centre
            EXPECT_GT(f.centreAccumulated().b, 0.05);
        } else {
            EXPECT_NEAR(f.centre().a, expected, 2e-4);
            EXPECT_NEAR(f.centreAccumulated().b, 0.5 * double(0.3f), 2e-4);
        }
    }
}

// docs/decisions.md D12: "skip when the interface alpha is 0" dropped the interior in front of the surface.
// Material 1 (translucent interior) in front of material 2 with a transparent 1 → 2 interface:
// the interior of 1 must be composited.
TEST_P(MaterialBugTest, McCompositesInteriorsBeforeTransparentInterfaces) {
    const VolumeSize vs{9, 9, 12};
    Scene s = labelScene(vs, labelsWhere(vs, [](int, int, int z) { return z >= 6 && z < 10 ? 1 : (z >= 2 && z < 6 ? 2 : 0); }), 2);
    s.tf.setTransition(0, 1, {0, 0, 0, 0});
    s.tf.setTransition(1, 1, {0, 1, 0, 0.25f});
    s.tf.setTransition(1, 2, {0, 0, 0, 0}); // transparent interface, as new cells default
    s.tf.setTransition(2, 2, {0, 0, 1, 0.25f});
    const double a1 = 1.0 - std::pow(1.0 - double(0.25f), 4);
    const Frame f = renderGl(context(), prepared(s, RenderMode::MaterialMC), downZ(vs, 40), 33, 33);
    EXPECT_NEAR(f.centreAccumulated().g, a1, 2e-4);
    EXPECT_NEAR(f.centre().a, 1.0 - std::pow(1.0 - double(0.25f), 8), 2e-4);
}

// docs/decisions.md D12: the initial MC normal was normalize(clip gradient) → NaN unless the entry lay on a
// face. With shading, cameras outside (entry surfaces at the box faces) and inside (entry at the
// near plane, inside a material) give finite pixels equal to the oracle, and the entry surface is
// shaded (differs from the unshaded colour).
TEST_P(MaterialBugTest, McInitialNormalIsNeverNaN) {
    const VolumeSize vs{10, 10, 10};
    Scene s = labelScene(vs, labelsWhere(vs, [](int x, int y, int z) {
                             if (x == 9 && y == 9 && z == 9) return 0;
                             return (x - 5) * (x - 5) + (y - 5) * (y - 5) + (z - 5) * (z - 5) < 6 ? 2 : 1;
                         }),
                         2);
    s.tf.setTransition(0, 1, {0.5f, 0.4f, 0.3f, 0.6f});
    s.tf.setTransition(1, 1, {0.2f, 0.2f, 0.8f, 0.05f});
    s.tf.setTransition(1, 2, {0.9f, 0.2f, 0.1f, 0.9f});
    Scene m = prepared(s, RenderMode::MaterialMC);
    m.settings.shading = true;
    for (const Camera& cam : {test::orbitCamera(10, 30, 20, 2.0), test::orbitCamera(10, 30, 20, 0.25), downZ(vs, 30)}) {
        const Frame f = renderGl(context(), m, cam, 33, 25);
        EXPECT_EQ(f.nonFinite(), 0u);
        const test::FloatDiff d = test::compareFloat(f.rgba, renderOracle(m, cam, 33, 25).rgba, 33, 25, 2.0 / 255.0);
        EXPECT_LE(d.fractionOver, 0.002) << d.worst;
    }
    Scene flat = m;
    flat.settings.shading = false;
    const glm::dvec4 shaded = renderGl(context(), m, downZ(vs, 30), 33, 33).centre();
    const glm::dvec4 plain = renderGl(context(), flat, downZ(vs, 30), 33, 33).centre();
    EXPECT_GT(std::abs(shaded.r - plain.r), 0.05) << "the entry surface is shaded with the face normal";
}

// docs/decisions.md D13: findSurfacePos returned the sentinel (−1,−1,−1) when it found no surface and the
// main loop lit the sample there. mvr's bisection reports failure, and the caller then leaves the
// interface unshaded.
TEST(MaterialSurfaceSearch, NoSurfaceIsReportedNotASentinel) {
    const VolumeSize vs{8, 8, 8};
    Scene s = labelScene(vs, labelsWhere(vs, [](int x, int y, int z) { return x + y + z == 0 ? 0 : 1; }), 1);
    s.settings.mode = RenderMode::MaterialEmbedded;
    const MaterialReference ref(s);
    // Inside the homogeneous material: no change within 6 steps in any direction.
    for (const glm::dvec3& d : {glm::dvec3(1, 0, 0), glm::dvec3(0, 0, -1), glm::normalize(glm::dvec3(1, 1, 1))})
        EXPECT_FALSE(ref.findSurface(glm::dvec3(4.2, 4.1, 4.3) - 0.5 * d, 0.25 * d, 10, 0.5).has_value());
    // Material 1 up to the (clamped) border: no surface either.
    EXPECT_FALSE(ref.findSurface({4.5, 4.5, 4.5}, {0.0, 0.0, 0.5}, 10, 0.5).has_value());
    // Towards the air voxel at the origin a surface is found, inside the bracket.
    const auto toAir = ref.findSurface({1.2, 1.2, 1.2}, glm::normalize(glm::dvec3(-1, -1, -1)) * 0.5, 10, 0.5);
    ASSERT_TRUE(toAir.has_value());
    EXPECT_GT(toAir->x, 0.0);
    EXPECT_LT(toAir->x, 1.2);
    // Normals: with no surface near any probe the estimate fails instead of returning garbage.
    EXPECT_FALSE(ref.estimateNormal({4.5, 4.5, 4.5}, {0, 0, 1}, 0.5, 1, 1, 1, 1, 1).has_value());
}

// docs/decisions.md D13: the probe directions were dir × (0,1,0), dir × (±1,±1,0): opposite pairs, all
// parallel to z for rays in the xy-plane, normalize(0) = NaN for rays along ±y or ±(1,1,0).
TEST(MaterialSurfaceSearch, ProbeDirectionsArePerpendicularAndIndependentForEveryRay) {
    std::vector<glm::dvec3> dirs = {{0, 1, 0},  {0, -1, 0}, {1, 0, 0},  {-1, 0, 0}, {0, 0, 1},
                                    {0, 0, -1}, {1, 1, 0},  {-1, -1, 0}, {1, -1, 0}, {0.3, 0.7, 0}};
    for (int i = 0; i < 200; ++i) {
        const double a = i * 0.7, b = i * 1.3;
        dirs.push_back({std::cos(a) * std::cos(b), std::sin(b), std::sin(a) * std::cos(b)});
    }
    for (glm::dvec3 d : dirs) {
        d = glm::normalize(d);
        glm::dvec3 e1, e2;
        material::orthonormalBasis(d, e1, e2);
        const glm::dvec3 u0 = material::probeDirection(e1, e2, 0), u1 = material::probeDirection(e1, e2, 1),
                         u2 = material::probeDirection(e1, e2, 2);
        for (const glm::dvec3& u : {u0, u1, u2}) {
            ASSERT_TRUE(std::isfinite(u.x) && std::isfinite(u.y) && std::isfinite(u.z));
            EXPECT_NEAR(glm::length(u), 1.0, 1e-12);
            EXPECT_NEAR(glm::dot(u, d), 0.0, 1e-12);
        }
        // Pairwise 120° apart: no two are parallel or opposite.
        EXPECT_NEAR(glm::dot(u0, u1), -0.5, 1e-12);
        EXPECT_NEAR(glm::dot(u1, u2), -0.5, 1e-12);
        EXPECT_NEAR(glm::dot(u2, u0), -0.5, 1e-12);
        EXPECT_NEAR(std::abs(glm::dot(glm::cross(u0, u1), d)), std::sqrt(3.0) / 2, 1e-12);
    }
}

// The same degenerate rays through the whole material-embedded shading path on the GPU: camera
// along +y, along (1,1,0)/√2, and a horizontal camera whose middle image row lies in the xy-plane
// (odd height): no NaN, and the oracle agrees.
TEST_P(MaterialBugTest, DegenerateRayDirectionsShadeWithoutNaN) {
    static const auto ph = test::sharedPhantom(20);
    Scene s = prepared(test::phantomScene(*ph), RenderMode::MaterialEmbedded);
    s.settings.shading = true;
    s.settings.clutterRemoval = true;
    const glm::dvec3 c(10.0);
    Camera alongY, diagonal, horizontal;
    alongY.target = diagonal.target = horizontal.target = c;
    alongY.eye = c - glm::dvec3(0, 40, 0);
    alongY.up = {0, 0, 1};
    diagonal.eye = c - 28.0 * glm::dvec3(1, 1, 0);
    diagonal.up = {0, 0, 1};
    horizontal.eye = c + glm::dvec3(33, 17, 0);
    horizontal.up = {0, 0, 1};
    for (const Camera& cam : {alongY, diagonal, horizontal}) {
        const Frame f = renderGl(context(), s, cam, 41, 31);
        EXPECT_EQ(f.nonFinite(), 0u);
        const test::FloatDiff d = test::compareFloat(f.rgba, renderOracle(s, cam, 41, 31).rgba, 41, 31, 2.0 / 255.0);
        EXPECT_LE(d.fractionOver, 0.002) << d.worst;
        EXPECT_GT(test::colorSum(f.rgba), 1.0);
    }
}

// docs/decisions.md K4: direction matters. Two materials side by side with T[1][2] red and T[2][1] blue: seen
// from the side of 1 the crossing is red, from the side of 2 blue, in every mode.
TEST_P(MaterialBugTest, TransitionDirectionMatters) {
    const VolumeSize vs{12, 9, 9};
    Scene s = labelScene(vs, labelsWhere(vs, [](int x, int, int) { return x >= 2 && x < 6 ? 1 : (x >= 6 && x < 10 ? 2 : 0); }), 2);
    s.tf.setTransition(1, 2, {1, 0, 0, 1});
    s.tf.setTransition(2, 1, {0, 0, 1, 1});
    Camera fromMinusX, fromPlusX;
    fromMinusX.target = fromPlusX.target = {6.0, 4.5, 4.5};
    fromMinusX.eye = {-30.0, 4.5, 4.5};
    fromPlusX.eye = {42.0, 4.5, 4.5};
    for (RenderMode m : kModes) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        const glm::dvec4 a = renderGl(context(), prepared(s, m), fromMinusX, 33, 33).centre();
        const glm::dvec4 b = renderGl(context(), prepared(s, m), fromPlusX, 33, 33).centre();
        EXPECT_NEAR(a.r, 1.0, 1e-5);
        EXPECT_NEAR(a.b, 0.0, 1e-5);
        EXPECT_NEAR(b.b, 1.0, 1e-5);
        EXPECT_NEAR(b.r, 0.0, 1e-5);
    }
}

// docs/decisions.md D5: up to 255 materials. A 16×16 grid of columns, material k in column k (the
// last cell air), each with its own surface colour: every material appears in the image, in every
// mode.
TEST_P(MaterialBugTest, TwoHundredFiftyFiveMaterialsRender) {
    const VolumeSize vs{16, 16, 2};
    Scene s = labelScene(vs, labelsWhere(vs, [](int x, int y, int) { return x + 16 * y < 255 ? x + 16 * y + 1 : 0; }),
                         255);
    for (int k = 1; k <= 255; ++k) s.tf.setTransition(0, k, {float(k) / 255.f, 0.5f, 1.f - float(k) / 255.f, 1.f});
    for (RenderMode m : kModes) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        const Frame f = renderGl(context(), prepared(s, m), downZ(vs, 30), 128, 128);
        std::set<int> seen;
        for (int y = 0; y < f.h; ++y)
            for (int x = 0; x < f.w; ++x) {
                const glm::dvec4 c = f.at(x, y);
                if (c.a > 0.99 && std::abs(c.g - 0.5) < 1e-4) seen.insert(int(std::lround(c.r * 255.0)));
            }
        EXPECT_EQ(seen.size(), 255u);
        EXPECT_EQ(seen.count(0), 0u);
        EXPECT_EQ(*seen.rbegin(), 255);
    }
}

// docs/decisions.md D11: a crossing on a clip-plane face got its normal computed but no shading. The cut
// surface (air → material at the clip face) is shaded with the clip face normal.
TEST_P(MaterialBugTest, ClipFaceCrossingIsShaded) {
    const VolumeSize vs{10, 10, 10};
    Scene s = labelScene(vs, labelsWhere(vs, [](int x, int y, int z) { return x + y + z == 27 ? 0 : 1; }), 1);
    s.tf.setTransition(0, 1, {0.4f, 0.3f, 0.2f, 1.f});
    s.settings.clipMax = {1.0, 1.0, 0.55};
    const Camera cam = test::orbitCamera(10, 20, 50, 2.5);
    // The centre pixel's ray enters the box through the clip face z = 5.5: the interface colour
    // there is Phong-lit with the face normal +z and the headlight.
    const ClipBox box = clipBoxVoxels(glm::dvec3(10.0), s.settings.clipMin, s.settings.clipMax);
    const FloatRay ray = shaderRay(cam, box.lo, box.hi, 0.5f, 16, 16, 33, 33);
    const glm::dvec3 entry(ray.origin + ray.tEnter * ray.dir);
    ASSERT_NEAR(entry.z, 5.5, 1e-4);
    for (RenderMode m : kModes) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        Scene shaded = prepared(s, m);
        shaded.settings.shading = true;
        const Frame on = renderGl(context(), shaded, cam, 33, 33);
        const Frame off = renderGl(context(), prepared(s, m), cam, 33, 33);
        const glm::dvec3 k = m == RenderMode::MaterialNN ? material::kPhongNN : material::kPhongSmooth;
        const glm::dvec3 lit = material::phongHeadlight({double(0.4f), double(0.3f), double(0.2f)}, entry, {0, 0, 1},
                                                        glm::dvec3(glm::vec3(cam.eye)), k);
        EXPECT_NEAR(off.centre().r, 0.4, 1e-5);
        EXPECT_GT(std::abs(lit.r - 0.4), 0.02);
        EXPECT_NEAR(on.centre().r, lit.r, 1e-3) << "lit with the clip face normal";
        EXPECT_NEAR(on.centre().g, lit.g, 1e-3);
        EXPECT_EQ(on.nonFinite(), 0u);
        const test::FloatDiff d = test::compareFloat(on.rgba, renderOracle(shaded, cam, 33, 33).rgba, 33, 33, 2.0 / 255.0);
        EXPECT_LE(d.fractionOver, 0.002) << d.worst;
    }
}

// Clutter removal (A.1: every material mode): an isolated voxel of material 2 inside material 1
// on the centre ray shows its red interface without clutter removal and disappears with it.
TEST_P(MaterialBugTest, ClutterRemovalDropsIsolatedVoxels) {
    const VolumeSize vs{9, 9, 9};
    Scene s = labelScene(vs, labelsWhere(vs, [](int x, int y, int z) {
                             if (x == 4 && y == 4 && z == 4) return 2;
                             return x == 0 && y == 0 && z == 0 ? 0 : 1;
                         }),
                         2);
    s.tf.setTransition(1, 2, {1, 0, 0, 1});
    for (RenderMode m : {RenderMode::MaterialNN, RenderMode::MaterialMC}) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        Scene on = prepared(s, m);
        on.settings.clutterRemoval = true;
        EXPECT_NEAR(renderGl(context(), prepared(s, m), downZ(vs, 30), 33, 33).centre().r, 1.0, 1e-5);
        EXPECT_NEAR(renderGl(context(), on, downZ(vs, 30), 33, 33).centre().r, 0.0, 1e-5);
    }
}

// docs/decisions.md D1: images agree across step sizes 0.25 / 0.5 / 1.0 (interiors exactly opacity-corrected,
// interfaces once per crossing). material-nn and material-mc do not step at all: identical bits.
TEST_P(MaterialBugTest, ImagesAgreeAcrossStepSizes) {
    // The material matrix the 3/255 bound was measured with (core/Phantom.h OpaqueShell); the
    // layered default shows more of the stepped interiors (mean 3.08/255 between steps 0.25 and 1).
    static const auto ph = test::sharedPhantom(32, 4, 7, PhantomMaterials::OpaqueShell);
    const Camera cam = test::orbitCamera(32, 30, 25, 1.8);
    for (RenderMode m : kModes) {
        SCOPED_TRACE(std::string(renderModeName(m)));
        Scene s = prepared(test::phantomScene(*ph), m);
        s.settings.shading = true;
        s.settings.stepSize = 0.25;
        const Frame fine = renderGl(context(), s, cam, 64, 64);
        for (double step : {0.5, 1.0}) {
            s.settings.stepSize = step;
            const Frame coarse = renderGl(context(), s, cam, 64, 64);
            double sum = 0, maxd = 0;
            for (std::size_t i = 0; i < fine.rgba.size(); ++i) {
                const double d = std::abs(double(fine.rgba[i]) - double(coarse.rgba[i]));
                sum += d;
                maxd = std::max(maxd, d);
            }
            const double mean = sum / double(fine.rgba.size());
            if (m == RenderMode::MaterialEmbedded)
                EXPECT_LT(mean, 3.0 / 255) << "step " << step;
            else
                EXPECT_EQ(maxd, 0.0) << "step " << step;
            RecordProperty(std::string(renderModeName(m)) + "_step" + std::to_string(step), std::to_string(mean * 255));
        }
    }
}

MVR_INSTANTIATE_FOR_BACKENDS(MaterialBugTest);

} // namespace
} // namespace mvr
