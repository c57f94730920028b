// GL vs CPU oracle for the two-step material modes (material-nn, material-embedded, material-mc,
// material-surfacenets):
// each mode × shading on/off × clutter removal on/off × cameras outside, inside, axis-aligned and
// grazing, plus clip boxes, step sizes and a second TF (transparent interiors, opaque surfaces —
// the thesis' Fig. 4.6 style), on both headless backends; ≤ 0.1 % of the pixels may differ by more
// than 2/255. One renderer per backend and mode renders all cases (the program compiles once).
// MVR_MATERIAL_TEST_PNG=DIR writes every GL image and its oracle image there.
#include "MaterialTestUtil.h"

#include "core/Phantom.h"
#include "render/GlTestContext.h"
#include "render/HeadlessContext.h"
#include "render/MaterialReference.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

using namespace mvr;
using namespace mvr::test;

namespace {

struct View {
    const char* name;
    double az, el, dist;
};

const View kViews[] = {
    {"outside", 35, 25, 2.0},
    {"inside", 20, 10, 0.2},
    {"axis", 0, 0, 2.0},
    {"grazing", 0, 89.9, 2.0},
};

// Transparent interiors with opaque, coloured surfaces (the thesis' Fig. 4.6 style): every
// interior clear, air → material surfaces opaque, material → material interfaces half opaque.
TransferFunction surfaceTf(const TransferFunction& base) {
    TransferFunction tf = base;
    const int m = tf.regionCount();
    const Rgba palette[5] = {{1, 0.6f, 0.1f, 1}, {0.2f, 0.8f, 1, 1}, {0.9f, 0.2f, 0.2f, 1}, {0.3f, 0.9f, 0.3f, 1},
                             {0.7f, 0.7f, 0.9f, 1}};
    for (int to = 1; to <= m; ++to) {
        Rgba c = palette[(to - 1) % 5];
        for (int from = 0; from <= m; ++from) {
            if (from == to) {
                tf.setTransition(from, to, {c.r, c.g, c.b, 0.f});
            } else {
                c.a = from == 0 ? 1.f : 0.5f;
                tf.setTransition(from, to, c);
            }
        }
        tf.setTransition(to, 0, {1, 1, 1, 0.3f}); // material → air (direction matters)
    }
    return tf;
}

class MaterialOracle : public ::testing::TestWithParam<std::tuple<GlBackend, RenderMode>> {};

TEST_P(MaterialOracle, GlMatchesCpuReference) {
    const auto [backend, mode] = GetParam();
    auto ctx = HeadlessContext::create(backend);
    Renderer renderer(ctx->limits());
    const int n = 24, w = 64, h = 48;
    static const auto ph = sharedPhantom(n);
    const char* pngDir = std::getenv("MVR_MATERIAL_TEST_PNG");

    auto check = [&](Scene& s, const Camera& cam, const std::string& label) {
        SCOPED_TRACE(label);
        renderer.render(s, cam, w, h);
        const std::vector<float> gl = renderer.readFloat();
        const std::vector<float> cpu = ReferenceRenderer(s).render(cam, w, h);
        const FloatDiff c = compareFloat(gl, cpu, w, h, 2.0 / 255.0);
        EXPECT_EQ(c.nonFinite, 0u);
        EXPECT_LE(c.fractionOver, 0.001) << "max diff " << c.maxDiff * 255 << "/255 at " << c.worst;
        EXPECT_GT(colorSum(gl), 1.0) << "nothing drawn";
        if (pngDir) {
            std::filesystem::create_directories(pngDir);
            const std::string stem = std::string(pngDir) + "/" + std::string(glBackendName(backend)) + "_" +
                                     std::string(renderModeName(mode)) + "_" + label;
            io::writePng(stem + "_gl.png", toImage8(gl, w, h));
            io::writePng(stem + "_oracle.png", toImage8(cpu, w, h));
        }
    };

    Scene s = phantomScene(*ph);
    s.settings.mode = mode;
    for (const View& v : kViews)
        for (bool shading : {false, true})
            for (bool clutter : {false, true}) {
                s.settings.shading = shading;
                s.settings.clutterRemoval = clutter;
                check(s, orbitCamera(n, v.az, v.el, v.dist),
                      std::string(v.name) + (shading ? "_shade" : "") + (clutter ? "_clutter" : ""));
            }
    // A clip box cutting through the structures (cut faces show their air → material surface).
    s.settings.clipMin = {0.2, 0.0, 0.1};
    s.settings.clipMax = {0.9, 0.6, 1.0};
    s.settings.shading = true;
    s.settings.clutterRemoval = false;
    check(s, orbitCamera(n, -40, 30, 2.0), "clip_shade");
    s.settings.clipMin = glm::dvec3(0.0);
    s.settings.clipMax = glm::dvec3(1.0);
    // Transparent interiors with opaque surfaces.
    s.tf = surfaceTf(ph->tf);
    check(s, orbitCamera(n, 60, -20, 2.0), "surfaces_shade");
    s.settings.shading = false;
    check(s, orbitCamera(n, 200, 5, 0.3), "surfaces_inside");
    if (mode == RenderMode::MaterialEmbedded) {
        s.tf = ph->tf;
        s.settings.shading = true;
        for (double step : {0.25, 1.0}) {
            s.settings.stepSize = step;
            check(s, orbitCamera(n, 120, 40, 2.0), "step" + std::to_string(int(step * 100)));
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Modes, MaterialOracle,
                         ::testing::Combine(::testing::ValuesIn(test::testBackends()),
                                            ::testing::Values(RenderMode::MaterialNN, RenderMode::MaterialEmbedded,
                                                              RenderMode::MaterialMC,
                                                              RenderMode::MaterialSurfaceNets)),
                         [](const auto& p) {
                             std::string m(renderModeName(std::get<1>(p.param)));
                             for (char& ch : m)
                                 if (ch == '-') ch = '_';
                             return std::string(glBackendName(std::get<0>(p.param))) + "_" + m;
                         });

} // namespace
