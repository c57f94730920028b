// GL vs CPU oracle (docs/architecture.md, "Mode passes"): each basic mode within 2/255 on
// ≥ 99.9 % of the pixels for cameras outside, inside, axis-aligned and grazing, several step sizes
// and clip boxes, on both headless backends.
#include "core/Phantom.h"
#include "core/TransferFunction.h"
#include "render/FloatImageCompare.h"
#include "render/GlTestContext.h"
#include "render/HeadlessContext.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

using namespace mvr;

namespace {

std::shared_ptr<const Phantom> phantom(int size, int dims) {
    PhantomParams p;
    p.size = size;
    p.dims = dims;
    p.seed = 7;
    return std::make_shared<const Phantom>(makePhantom(p));
}

Scene sceneOf(const Phantom& ph) {
    Scene s;
    s.name = "oracle";
    s.volume = std::make_shared<Volume>(ph.volume);
    s.embedding = std::make_shared<Embedding>(ph.embedding);
    s.tf = ph.tf;
    return s;
}

Camera orbit(double n, double azDeg, double elDeg, double dist) {
    Camera c;
    c.target = glm::dvec3(n / 2);
    const double az = glm::radians(azDeg), el = glm::radians(elDeg);
    c.eye = c.target + dist * n * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    if (std::abs(elDeg) > 89.0) c.up = {0, 0, 1};
    return c;
}

using test::compareFloat; // a non-finite value on either side is over; sizes must agree

constexpr double kBasicOracleLevels = 0.5;

// Pixels of a straight-RGBA image over the default black background that show something.
int drawnPixels(const std::vector<float>& img) {
    int n = 0;
    for (std::size_t i = 0; i + 3 < img.size(); i += 4)
        n += std::max({img[i], img[i + 1], img[i + 2]}) > 4.f / 255.f ? 1 : 0;
    return n;
}

struct OracleCase {
    const char* name;
    RenderMode mode;
    double az, el, dist; // orbit around the centre; dist < 0.5 puts the camera inside
    double step;
    glm::dvec3 clipMin{0.0}, clipMax{1.0};
    int dims = 4;
};

std::ostream& operator<<(std::ostream& o, const OracleCase& c) { return o << c.name; }

class Oracle : public ::testing::TestWithParam<std::tuple<GlBackend, OracleCase>> {};

TEST_P(Oracle, GlMatchesCpuReference) {
    const auto [backend, oc] = GetParam();
    auto ctx = HeadlessContext::create(backend);
    Renderer renderer(ctx->limits());
    const int n = 24, w = 64, h = 48;
    auto ph = phantom(n, oc.dims);
    Scene s = sceneOf(*ph);
    s.settings.mode = oc.mode;
    s.settings.stepSize = oc.step;
    s.settings.clipMin = oc.clipMin;
    s.settings.clipMax = oc.clipMax;
    s.settings.mipDimension = oc.dims - 1;
    const Camera cam = orbit(n, oc.az, oc.el, oc.dist);
    renderer.render(s, cam, w, h);
    const std::vector<float> gl = renderer.readFloat();
    const std::vector<float> cpu = ReferenceRenderer(s).render(cam, w, h);
    // The measured agreement of the basic modes and MIP is ≤ 0.08/255 (tests/render/tolerances.json,
    // oracle-basic): every pixel within 0.5/255.
    const test::FloatDiff c = compareFloat(gl, cpu, w, h, kBasicOracleLevels / 255.0);
    EXPECT_EQ(c.fractionOver, 0.0) << "max diff " << c.maxDiff * 255 << "/255 at " << c.worst;
    std::printf("%s: max diff %.4f/255\n", oc.name, c.maxDiff * 255);
    // A real share of the image must be drawn, or the comparison would be (nearly) vacuous: at
    // least 5 % of the pixels differ from the black background by more than 4/255, in both images.
    EXPECT_GE(drawnPixels(gl), w * h / 20) << "GPU image nearly blank";
    EXPECT_GE(drawnPixels(cpu), w * h / 20) << "oracle image nearly blank";
}

// A clip face on a voxel boundary: the voxels beyond it are clipped away and must not show. The
// first sample of every ray sits on the face, where floor(p) rounds either way (before the fix
// ≈ 70 % of the pixels showed the clipped-away red layer, on the GPU and in the oracle alike).
TEST(OracleClip, NnNeverShowsAVoxelBeyondAClipFaceOnAVoxelBoundary) {
    const int n = 16;
    std::vector<float> values(std::size_t(n) * n * n), xy;
    for (int z = 0; z < n; ++z)
        for (int i = 0; i < n * n; ++i) {
            const float v = z >= n / 2 ? 1.f : 0.f; // z ≥ 8 red, z < 8 green
            values[std::size_t(z) * n * n + std::size_t(i)] = v;
            xy.push_back(v);
            xy.push_back(v);
        }
    Scene s;
    s.volume = std::make_shared<Volume>(VolumeSize{n, n, n}, 1, values);
    s.embedding = std::make_shared<Embedding>(xy);
    TfRegion green, red;
    green.rectMin = {0.0, 0.0};
    green.rectMax = {0.3, 0.3};
    green.color = {0.f, 1.f, 0.f, 1.f};
    red.rectMin = {0.7, 0.7};
    red.rectMax = {1.0, 1.0};
    red.color = {1.f, 0.f, 0.f, 1.f};
    s.tf.addRegion(green);
    s.tf.addRegion(red);
    s.settings.mode = RenderMode::NN;
    s.settings.stepSize = 0.5;
    for (const bool fromAbove : {true, false}) {
        // Keep z < 8 and look at the face from +z, or keep z ≥ 8 and look from −z: either way the
        // kept side faces the camera across the clip plane z = 8.
        s.settings.clipMin = {0.0, 0.0, fromAbove ? 0.0 : 0.5};
        s.settings.clipMax = {1.0, 1.0, fromAbove ? 0.5 : 1.0};
        Camera cam;
        cam.target = glm::dvec3(n / 2.0);
        cam.eye = cam.target + glm::dvec3(0.3, 0.2, fromAbove ? 2.5 * n : -2.5 * n);
        const std::vector<float> cpu = ReferenceRenderer(s).render(cam, 48, 48);
        auto ctx = HeadlessContext::create(test::anyTestBackend());
        Renderer renderer(ctx->limits());
        renderer.render(s, cam, 48, 48);
        const std::vector<float> gl = renderer.readFloat();
        for (const auto* img : {&cpu, &gl}) {
            int hit = 0, wrong = 0;
            for (std::size_t i = 0; i < img->size(); i += 4) {
                const float r = (*img)[i], g = (*img)[i + 1];
                if (r + g < 0.5f) continue; // background
                ++hit;
                wrong += fromAbove ? r > g : g > r; // the clipped-away side's colour dominates
            }
            EXPECT_GT(hit, 500) << (img == &cpu ? "oracle" : "gl");
            EXPECT_EQ(wrong, 0) << (img == &cpu ? "oracle" : "gl") << (fromAbove ? " from above" : " from below")
                                << ", of " << hit << " pixels";
        }
        EXPECT_LE(compareFloat(gl, cpu, 48, 48, 2.0 / 255.0).fractionOver, 0.001);
    }
}

// A translucent background: images leave mvr straight (PNG), so a pixel's colour is the colour
// composited over the background divided by the combined alpha — a green-only scene over a
// transparent background stays pure green at partial alpha (before: premultiplied, g ≈ alpha).
TEST(OracleBackground, ATranslucentBackgroundGivesStraightColours) {
    auto ph = phantom(16, 4);
    Scene s = sceneOf(*ph);
    s.tf = TransferFunction();
    TfRegion all;
    all.rectMin = {0.0, 0.0};
    all.rectMax = {1.0, 1.0};
    all.color = {0.f, 1.f, 0.f, 0.02f};
    s.tf.addRegion(all);
    s.settings.mode = RenderMode::Preclass;
    const Camera cam = orbit(16, 30, 20, 2.0);
    auto ctx = HeadlessContext::create(test::anyTestBackend());
    Renderer renderer(ctx->limits());
    for (const glm::dvec4 bg : {glm::dvec4(0, 0, 0, 0), glm::dvec4(1, 0, 1, 0.5), glm::dvec4(0.2, 0.4, 0.6, 1.0)}) {
        s.settings.background = bg;
        renderer.render(s, cam, 40, 32);
        const std::vector<float> gl = renderer.readFloat();
        const std::vector<float> cpu = ReferenceRenderer(s).render(cam, 40, 32);
        EXPECT_LE(compareFloat(gl, cpu, 40, 32, 2.0 / 255.0).fractionOver, 0.001) << "background a " << bg.a;
        int partial = 0;
        for (std::size_t i = 0; i < gl.size(); i += 4) {
            const float a = gl[i + 3];
            if (bg.a == 0.0) {
                if (a <= 0.f) continue;
                EXPECT_NEAR(gl[i + 1], 1.0, 1e-3) << "pixel " << i / 4 << " alpha " << a; // pure green
                EXPECT_NEAR(gl[i], 0.0, 1e-3);
                partial += a < 0.9f;
            } else if (bg.a == 0.5 && a > 0.5f + 1e-3f) {
                // Over magenta at ½: green mixes in, red and blue equal, every channel ≤ 1.
                EXPECT_NEAR(gl[i], gl[i + 2], 1e-4);
                EXPECT_LE(gl[i + 1], 1.0f + 1e-5f);
                ++partial;
            } else if (bg.a == 1.0) {
                EXPECT_EQ(a, 1.0f);
            }
        }
        if (bg.a < 1.0) {
            EXPECT_GT(partial, 50) << "background a " << bg.a;
        }
    }
}

// MIP normalises by the range of what shows: masked voxels are air, so their values (here 10×
// the unmasked maximum) change nothing (before, the range included them: the image went dark).
TEST(OracleMip, MaskedVoxelsDoNotChangeTheNormalisation) {
    auto ph = phantom(16, 4);
    Scene s = sceneOf(*ph);
    ASSERT_GT(s.volume->maskedCount(), 0);
    s.settings.mode = RenderMode::MIP;
    s.settings.mipDimension = 0;
    const Camera cam = orbit(16, 30, 20, 2.0);
    std::vector<float> values(s.volume->values().begin(), s.volume->values().end());
    const int d = s.volume->dims();
    const float top = s.volume->unmaskedRange(0).max;
    for (std::int64_t v = 0; v < s.volume->voxelCount(); ++v)
        if (s.volume->masked(v)) values[std::size_t(v * d)] = 10.f * std::abs(top) + 10.f;
    Scene loud = s;
    auto vol = std::make_shared<Volume>(s.volume->size(), d, values);
    vol->setMask(s.volume->mask());
    EXPECT_EQ(vol->unmaskedRange(0).max, top);
    EXPECT_GT(vol->range(0).max, top);
    loud.volume = vol;
    auto ctx = HeadlessContext::create(test::anyTestBackend());
    Renderer renderer(ctx->limits());
    renderer.render(s, cam, 40, 32);
    const std::vector<float> quiet = renderer.readFloat();
    renderer.render(loud, cam, 40, 32);
    const std::vector<float> gl = renderer.readFloat();
    double sum = 0;
    for (std::size_t i = 0; i < quiet.size(); i += 4) sum += quiet[i];
    EXPECT_GT(sum, 10.0);
    EXPECT_LE(compareFloat(gl, quiet, 40, 32, 2.0 / 255.0).fractionOver, 0.001);
    EXPECT_LE(compareFloat(ReferenceRenderer(loud).render(cam, 40, 32), quiet, 40, 32, 2.0 / 255.0).fractionOver, 0.001);
}

// Masked voxels are air in MIP too: a ray that meets only masked voxels shows the background
// (before: the maximum stayed at the minimum and the pixel came out opaque black), and GL and the
// oracle agree.
TEST(OracleMip, RaysThroughMaskedAirShowTheBackground) {
    const int n = 10;
    std::vector<float> values(std::size_t(n) * n * n, 0.f), xy;
    std::vector<std::uint8_t> mask(values.size(), 1);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const std::size_t i = std::size_t(x + n * (y + n * z));
                const bool inner = x >= 3 && x < 7 && y >= 3 && y < 7 && z >= 3 && z < 7;
                if (inner) {
                    mask[i] = 0;
                    values[i] = float(x + y + z); // 9 … 18 over the unmasked block
                }
                xy.push_back(float(i % 7));
                xy.push_back(float(i % 5));
            }
    Scene s;
    auto vol = std::make_shared<Volume>(VolumeSize{n, n, n}, 1, values);
    vol->setMask(mask);
    s.volume = vol;
    s.embedding = std::make_shared<Embedding>(xy);
    s.settings.mode = RenderMode::MIP;
    s.settings.background = {1.0, 1.0, 1.0, 1.0};
    Camera cam;
    cam.target = glm::dvec3(n / 2.0);
    cam.eye = cam.target + glm::dvec3(0.4, 0.3, 2.2 * n);
    auto ctx = HeadlessContext::create(test::anyTestBackend());
    Renderer renderer(ctx->limits());
    renderer.render(s, cam, 48, 48);
    const std::vector<float> gl = renderer.readFloat();
    const std::vector<float> cpu = ReferenceRenderer(s).render(cam, 48, 48);
    EXPECT_LE(compareFloat(gl, cpu, 48, 48, 2.0 / 255.0).fractionOver, 0.001);
    int black = 0, white = 0, grey = 0;
    for (std::size_t i = 0; i < gl.size(); i += 4) {
        const float g = gl[i];
        black += g < 0.02f;
        white += g > 0.999f;
        grey += g >= 0.02f && g <= 0.999f;
    }
    EXPECT_EQ(black, 0) << "pixels of masked air drawn black";
    EXPECT_GT(white, 48 * 48 / 2); // the box around the block is air: background
    EXPECT_GT(grey, 50);           // the block itself
}

const OracleCase kCases[] = {
    {"embedded_oblique", RenderMode::Embedded, 35, 25, 2.0, 0.5},
    {"embedded_axis", RenderMode::Embedded, 0, 0, 2.0, 0.5},
    {"embedded_inside", RenderMode::Embedded, 20, 10, 0.2, 0.5},
    {"embedded_grazing", RenderMode::Embedded, 0, 89.9, 2.0, 0.5},
    {"embedded_step025_clip", RenderMode::Embedded, -40, 30, 2.0, 0.25, {0.2, 0.0, 0.1}, {0.9, 0.6, 1.0}},
    {"embedded_step1", RenderMode::Embedded, 60, -20, 2.0, 1.0},
    {"preclass_oblique", RenderMode::Preclass, 35, 25, 2.0, 0.5},
    {"preclass_inside", RenderMode::Preclass, 200, 5, 0.25, 0.5},
    {"preclass_clip", RenderMode::Preclass, 120, 40, 2.0, 0.25, {0.0, 0.3, 0.0}, {1.0, 0.8, 0.5}},
    {"nn_oblique", RenderMode::NN, 35, 25, 2.0, 0.5},
    {"nn_axis", RenderMode::NN, 90, 0, 2.0, 1.0},
    {"nn_inside", RenderMode::NN, -60, -30, 0.3, 0.5},
    {"mip_oblique", RenderMode::MIP, 35, 25, 2.0, 0.5},
    {"mip_d1_axis", RenderMode::MIP, 0, 0, 2.0, 0.5, {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 1},
    {"embedded_d16", RenderMode::Embedded, 10, 50, 1.6, 0.5, {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 16},
};

INSTANTIATE_TEST_SUITE_P(Modes, Oracle,
                         ::testing::Combine(::testing::ValuesIn(test::testBackends()),
                                            ::testing::ValuesIn(kCases)),
                         [](const auto& p) {
                             return std::string(glBackendName(std::get<0>(p.param))) + "_" +
                                    std::get<1>(p.param).name;
                         });

} // namespace
