// Numerical stress of the two-step material modes (material-nn, material-embedded, material-mc,
// material-surfacenets):
// cells with three or more materials, isolated voxels (clutter), one-voxel-thick structures, rays
// running exactly along voxel and dual-cell edges and faces, step sizes 0.05 and 4, and a few
// hundred seeded random cameras inside and outside. Every image must be finite (no NaN/Inf
// pixel), rendering must not fail, and rendering the same frame twice must give identical bits.
// A sample of the frames is also compared with the CPU oracle (loosely: these are worst cases;
// render/FloatImageCompare.h: a non-finite value on either side is over, and sizes must agree).
#include "render/GlTestContext.h"
#include "render/MaterialTestUtil.h"

#include "render/FloatImageCompare.h"

#include "core/Random.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <array>

namespace mvr {
namespace {

using test::GlContextTest;
using test::labelsWhere;

constexpr RenderMode kModes[] = {RenderMode::MaterialNN, RenderMode::MaterialEmbedded, RenderMode::MaterialMC,
                                 RenderMode::MaterialSurfaceNets};
constexpr int kModeCount = int(std::size(kModes));


// Every transition visible and distinct: interiors translucent, interfaces half opaque, so every
// crossing and segment shows in the image.
void colourfulTransitions(TransferFunction& tf, std::uint64_t seed) {
    Random rng(seed);
    const int m = tf.regionCount();
    for (int from = 0; from <= m; ++from)
        for (int to = 0; to <= m; ++to) {
            const float a = from == to ? (to == 0 ? 0.f : 0.08f) : 0.45f;
            tf.setTransition(from, to, {float(rng.uniform()), float(rng.uniform()), float(rng.uniform()), a});
        }
}

// Random materials 1..5 with 30 % air: most cells hold three or more materials, many voxels are
// isolated.
Scene randomScene(int n, std::uint64_t seed) {
    Random rng(seed);
    const VolumeSize vs{n, n, n};
    std::vector<std::uint8_t> l(std::size_t(n) * n * n);
    for (auto& v : l) v = std::uint8_t(rng.uniform() < 0.3 ? 0 : 1 + int(rng.uniform() * 5.0));
    Scene s = test::labelScene(vs, l, 5);
    colourfulTransitions(s.tf, seed + 1);
    return s;
}

// One-voxel-thick planes along each axis, a one-voxel line along the diagonal, isolated voxels.
Scene thinScene(int n) {
    const VolumeSize vs{n, n, n};
    Scene s = test::labelScene(vs, labelsWhere(vs, [n](int x, int y, int z) {
                                   if (x == n / 2) return 1;
                                   if (y == n / 3) return 2;
                                   if (z == 2 * n / 3) return 3;
                                   if (x == y && y == z) return 4;
                                   if ((x * 7 + y * 3 + z * 5) % 23 == 0) return 5;
                                   return 0;
                               }),
                               5);
    colourfulTransitions(s.tf, 99);
    return s;
}

Camera randomCamera(Random& rng, int n) {
    Camera c;
    const glm::dvec3 centre(n / 2.0);
    const bool inside = rng.uniform() < 0.3;
    auto dir = [&] {
        glm::dvec3 d;
        do d = glm::dvec3(rng.normal(), rng.normal(), rng.normal());
        while (glm::length(d) < 1e-3);
        return glm::normalize(d);
    };
    if (inside) {
        c.eye = glm::dvec3(rng.uniform(0.5, n - 0.5), rng.uniform(0.5, n - 0.5), rng.uniform(0.5, n - 0.5));
        c.target = c.eye + dir();
    } else {
        c.eye = centre + dir() * (n * rng.uniform(0.9, 3.0));
        c.target = centre + glm::dvec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)) * double(n);
    }
    c.fovYDeg = rng.uniform(10.0, 90.0);
    glm::dvec3 up = dir();
    const glm::dvec3 f = glm::normalize(c.target - c.eye);
    if (std::abs(glm::dot(up, f)) > 0.95) up = std::abs(f.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
    c.up = up;
    return c;
}

struct Checker {
    HeadlessContext& ctx;
    Renderer renderer;
    explicit Checker(HeadlessContext& c) : ctx(c), renderer(c.limits()) {}

    // Renders twice: finite and bit-identical; returns the image.
    std::vector<float> check(const Scene& s, const Camera& cam, int w, int h, const std::string& what) {
        renderer.render(s, cam, w, h);
        std::vector<float> a = renderer.readFloat();
        renderer.render(s, cam, w, h);
        const std::vector<float> b = renderer.readFloat();
        std::size_t bad = 0;
        for (float v : a) bad += std::isfinite(v) ? 0 : 1;
        EXPECT_EQ(bad, 0u) << what << ": non-finite values";
        EXPECT_TRUE(a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0)
            << what << ": two renders differ";
        return a;
    }
};

std::string describe(const Scene& s, const Camera& c) {
    char buf[400];
    std::snprintf(buf, sizeof buf, "%s shading %d clutter %d step %g eye (%g %g %g) target (%g %g %g) up (%g %g %g) fov %g",
                  std::string(renderModeName(s.settings.mode)).c_str(), int(s.settings.shading),
                  int(s.settings.clutterRemoval), s.settings.stepSize, c.eye.x, c.eye.y, c.eye.z, c.target.x,
                  c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fovYDeg);
    return buf;
}

using MaterialStress = GlContextTest;

// Rays along cube edges and faces against the oracle, at what is measured on llvmpipe (both
// backends alike): of 504 renders × 289 px, 49 px over 2/255 (0.034 %), at most 3 in one render,
// at most 10.3/255 in material-nn/-embedded, and in material-mc single pixels up to 114/255 —
// rays that meet a marching-cubes triangle where the hit test's epsilons (material_mc.frag's
// triangleHit) decide differently in float (GPU) and double (oracle); one centre (axis) ray
// differs (shaded material-embedded along x = 0.5, by 8.4/255).
constexpr double kEdgeThreshold = 2.0 / 255.0;
constexpr double kEdgeMaxFraction = 0.0005;
constexpr std::int64_t kEdgeMaxPerRender = 3;
constexpr double kEdgeMaxDiff = 12.0 / 255.0;   // material-nn, material-embedded
constexpr double kEdgeMaxDiffMc = 128.0 / 255.0; // the triangle modes (material-mc, material-surfacenets): the
                                                   // triangle-hit epsilons (above); surfacenets measured 45/255 in 1 px
constexpr int kEdgeMaxCentreOff = 1;

TEST_P(MaterialStress, SeededRandomCameras) {
    Checker chk(context());
    const Scene scenes[] = {randomScene(12, 5), thinScene(13)};
    static const auto ph = test::sharedPhantom(16, 3, 11);
    Scene phantom = test::phantomScene(*ph);
    Random rng(2024);
    int compared = 0;
    for (int i = 0; i < 320; ++i) {
        Scene s = i % 3 == 2 ? phantom : scenes[i % 3];
        const int n = s.volume->width();
        s.settings.mode = kModes[(i / 3) % kModeCount];
        s.settings.shading = rng.uniform() < 0.5;
        s.settings.clutterRemoval = rng.uniform() < 0.5;
        if (rng.uniform() < 0.3) {
            const double a = rng.uniform(0.0, 0.6), b = rng.uniform(0.4, 1.0);
            s.settings.clipMin = {a, rng.uniform(0.0, 0.3), 0.0};
            s.settings.clipMax = {std::max(a, b), 1.0, rng.uniform(0.5, 1.0)};
        }
        s.settings.stepSize = rng.uniform() < 0.5 ? 0.5 : rng.uniform(0.05, 2.0);
        const Camera cam = randomCamera(rng, n);
        const std::string what = "camera " + std::to_string(i) + ": " + describe(s, cam);
        const std::vector<float> gl = chk.check(s, cam, 24, 18, what);
        if (i % 8 == 0) {
            ++compared;
            const test::FloatDiff d =
                test::compareFloat(gl, ReferenceRenderer(s).render(cam, 24, 18), 24, 18, 2.0 / 255.0);
            EXPECT_LE(d.fractionOver, 0.01) << what << ": " << d.worst;
        }
    }
    EXPECT_GT(compared, 30);
}

// Rays exactly along voxel edges, voxel faces, dual-cell edges and faces (integer and
// half-integer coordinates, axis-parallel), through multi-material cells and thin structures.
// Every image is compared with the CPU oracle, which walks the same cells (its DDA and ray set-up
// are the shader's float expressions), so an axis ray on a cell boundary must be classified alike;
// the centre pixel (the ray exactly on the line) is held to the oracle on its own.
TEST_P(MaterialStress, RaysAlongCubeEdgesAndFaces) {
    Checker chk(context());
    const int n = 12;
    int renders = 0, drawn = 0, centreOff = 0;
    std::int64_t over = 0;
    double worst = 0;
    std::string worstWhat;
    std::map<std::string, std::array<double, 3>> byMode; // renders with a pixel over, pixels over, worst
    const Scene base = randomScene(n, 17);
    const double offsets[][2] = {{6.0, 6.0}, {6.0, 6.5}, {6.5, 6.5}, {0.0, 0.0}, {12.0, 12.0}, {0.5, 6.0}, {6.25, 6.0}};
    for (RenderMode m : kModes)
        for (bool shading : {false, true})
            for (bool clutter : {false, true})
                for (int axis = 0; axis < 3; ++axis)
                    for (const auto& o : offsets)
                        for (int sign : {-1, 1}) {
                            Scene s = base;
                            s.settings.mode = m;
                            s.settings.shading = shading;
                            s.settings.clutterRemoval = clutter;
                            Camera c;
                            glm::dvec3 p(0.0);
                            p[(axis + 1) % 3] = o[0];
                            p[(axis + 2) % 3] = o[1];
                            p[axis] = sign > 0 ? -20.0 : n + 20.0;
                            c.eye = p;
                            p[axis] = n / 2.0;
                            c.target = p;
                            c.up = glm::dvec3(0.0);
                            c.up[(axis + 1) % 3] = 1.0;
                            // Odd size: the centre pixel's ray is exactly the axis line.
                            const std::string what = describe(s, c);
                            const std::vector<float> img = chk.check(s, c, 17, 17, what);
                            const std::vector<float> cpu = ReferenceRenderer(s).render(c, 17, 17);
                            const test::FloatDiff d = test::compareFloat(img, cpu, 17, 17, kEdgeThreshold);
                            ++renders;
                            const std::int64_t px = std::int64_t(std::lround(d.fractionOver * 17 * 17));
                            over += px;
                            auto& bm = byMode[std::string(renderModeName(m)) + (shading ? " shaded" : "")];
                            bm[0] += px > 0 ? 1 : 0;
                            bm[1] += double(px);
                            bm[2] = std::max(bm[2], d.maxDiff * 255);
                            if (d.maxDiff > worst) worst = d.maxDiff, worstWhat = what + ": " + d.worst;
                            const std::size_t centre = 4 * (8 * 17 + 8);
                            double dc = 0, alpha = 0;
                            for (int k = 0; k < 4; ++k) dc = std::max(dc, double(std::abs(img[centre + k] - cpu[centre + k])));
                            for (std::size_t i = 3; i < img.size(); i += 4) alpha += img[i];
                            if (dc > kEdgeThreshold) {
                                ++centreOff;
                                std::printf("  centre pixel over: %s: %.3f/255\n", what.c_str(), dc * 255);
                            }
                            drawn += alpha > 17 * 17 * 0.05 ? 1 : 0;
                            EXPECT_LE(d.maxDiff, m == RenderMode::MaterialMC || m == RenderMode::MaterialSurfaceNets ? kEdgeMaxDiffMc
                                                                                                      : kEdgeMaxDiff)
                                << what << ": " << d.worst;
                            EXPECT_LE(px, kEdgeMaxPerRender) << what << ": " << d.worst;
                        }
    std::printf("edges and faces: %d renders, %d with more than 5 %% coverage, %lld px over %.2f/255, %d centre "
                "pixels over, worst %.3f/255 (%s)\n",
                renders, drawn, static_cast<long long>(over), kEdgeThreshold * 255, centreOff, worst * 255,
                worstWhat.c_str());
    for (const auto& [mode, v] : byMode)
        std::printf("  %s: %g renders with pixels over, %g px over, worst %.3f/255\n", mode.c_str(), v[0], v[1], v[2]);
    EXPECT_LE(double(over), kEdgeMaxFraction * renders * 17 * 17);
    EXPECT_LE(centreOff, kEdgeMaxCentreOff);
    EXPECT_GT(drawn, renders / 2) << "most views must show the scene, or the comparison is vacuous";
}

// Extreme step sizes for the fixed-step mode, with shading and clutter removal.
TEST_P(MaterialStress, ExtremeStepSizes) {
    Checker chk(context());
    static const auto ph = test::sharedPhantom(16, 3, 3);
    const Scene scenes[] = {test::phantomScene(*ph), randomScene(10, 3), thinScene(11)};
    Random rng(77);
    for (const Scene& base : scenes)
        for (double step : {0.05, 4.0})
            for (int k = 0; k < 4; ++k) {
                Scene s = base;
                s.settings.mode = RenderMode::MaterialEmbedded;
                s.settings.stepSize = step;
                s.settings.shading = k & 1;
                s.settings.clutterRemoval = k & 2;
                const Camera cam = randomCamera(rng, s.volume->width());
                const std::vector<float> gl = chk.check(s, cam, 24, 18, describe(s, cam));
                const test::FloatDiff d =
                    test::compareFloat(gl, ReferenceRenderer(s).render(cam, 24, 18), 24, 18, 2.0 / 255.0);
                EXPECT_LE(d.fractionOver, 0.01) << describe(s, cam) << ": " << d.worst;
            }
}

// Cells with three or more materials: material-mc's "other" material is deterministic (majority,
// ties to the lowest ID), material-surfacenets' far-side material too, and GL agrees with the
// oracle on a volume where almost every cell is such.
TEST_P(MaterialStress, MultiMaterialCellsMatchTheOracle) {
    Checker chk(context());
    Scene s = randomScene(10, 41);
    for (RenderMode m : {RenderMode::MaterialMC, RenderMode::MaterialSurfaceNets})
    for (bool shading : {false, true}) {
        s.settings.mode = m;
        s.settings.shading = shading;
        for (const Camera& cam : {test::orbitCamera(10, 30, 20, 2.0), test::orbitCamera(10, -70, -35, 1.6),
                                  test::orbitCamera(10, 10, 5, 0.2)}) {
            const std::vector<float> gl = chk.check(s, cam, 40, 30, describe(s, cam));
            const test::FloatDiff d =
                test::compareFloat(gl, ReferenceRenderer(s).render(cam, 40, 30), 40, 30, 2.0 / 255.0);
            EXPECT_LE(d.fractionOver, 0.005) << describe(s, cam) << ": " << d.worst;
        }
    }
}

MVR_INSTANTIATE_FOR_BACKENDS(MaterialStress);

} // namespace
} // namespace mvr
