// Extreme data values in every mode (issue 21, finding 5): a renderer must be scale-invariant where
// the maths is. Each volume below is a transform of the phantom's that leaves every mode's exact
// image unchanged — a power-of-ten scale (×1e±20, ×1e-40 into denormals), an affine map onto
// ±FLT_MAX, constant channels added to one varying channel — and each image is compared with the
// image of the untransformed volume: finite everywhere, the same pixels covered (no lost image),
// and the same colours up to float rounding. Before the fix the full-data modes lost most of the
// image at ×1e20 and ±FLT_MAX (squared distances overflowed), and MIP showed only black for
// denormal data (the GPU flushed the channel to zero).
#include "core/Phantom.h"
#include "render/HeadlessContext.h"
#include "render/Renderer.h"

#include "render/FloatImageCompare.h"
#include "render/GlTestContext.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <unistd.h>

using namespace mvr;

namespace {

constexpr int kSize = 40;

const RenderMode kModes[] = {RenderMode::NN,         RenderMode::Preclass,   RenderMode::Embedded,
                             RenderMode::Full,       RenderMode::MaterialNN, RenderMode::MaterialMC,
                             RenderMode::MaterialEmbedded, RenderMode::MaterialFull, RenderMode::MIP};

Phantom basePhantom() {
    PhantomParams p;
    p.size = 12;
    p.dims = 4;
    p.seed = 5;
    return makePhantom(p);
}

Volume transformed(const Volume& v, const std::function<float(float, int)>& f) {
    std::vector<float> out(v.values().size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = f(v.values()[i], int(i % std::size_t(v.dims())));
    Volume r(v.size(), v.dims(), std::move(out), "transformed");
    if (v.hasMask()) r.setMask(v.mask());
    return r;
}

Scene sceneOf(const Phantom& ph, const Volume& vol, RenderMode mode) {
    Scene s;
    s.volume = std::make_shared<Volume>(vol);
    s.embedding = std::make_shared<Embedding>(ph.embedding);
    s.tf = ph.tf;
    s.settings.mode = mode;
    FullDataParams& f = s.settings.fullData;
    f.exactMaxPoints = 0; // the graph index, not an exact search of the few voxels
    f.indexCache = (std::filesystem::temp_directory_path() / ("mvr-extreme-" + std::to_string(::getpid()))).string();
    return s;
}

struct Case {
    const char* name;
    std::function<float(float, int)> f;
    double over = 0.02; // fraction of pixels allowed beyond 2/255 (rounding of the transform)
};

std::int64_t covered(const std::vector<float>& img) {
    std::int64_t n = 0;
    for (std::size_t i = 3; i < img.size(); i += 4) n += img[i] > 0.01f;
    return n;
}

class ExtremeValues : public ::testing::TestWithParam<GlBackend> {};

TEST_P(ExtremeValues, EveryModeKeepsTheImageOfTheUnscaledVolume) {
    auto ctx = HeadlessContext::create(GetParam());
    Renderer renderer(ctx->limits());
    const Phantom ph = basePhantom();
    const Volume& base = ph.volume;
    // The phantom's values lie in [lo, hi]; the affine map sends them onto [−FLT_MAX, FLT_MAX]·(1 − 2^-20).
    float lo = base.range(0).min, hi = base.range(0).max;
    for (int k = 1; k < base.dims(); ++k) lo = std::min(lo, base.range(k).min), hi = std::max(hi, base.range(k).max);
    const double half = 0.5 * (double(hi) - double(lo)), mid = 0.5 * (double(hi) + double(lo));
    const double big = double(FLT_MAX) * (1.0 - std::ldexp(1.0, -20));
    const Case cases[] = {
        {"x1e20", [](float x, int) { return float(double(x) * 1e20); }},
        {"x1e-20", [](float x, int) { return float(double(x) * 1e-20); }},
        {"x1e-40 (denormals)", [](float x, int) { return float(double(x) * 1e-40); }, 0.05},
        {"onto ±FLT_MAX", [&](float x, int) { return float((double(x) - mid) / half * big); }},
        {"x1e20 plus a constant dimension", [](float x, int k) { return k == 3 ? 1e20f : float(double(x) * 1e20); }},
    };
    const Camera cam = Camera::framing(base.size());
    for (RenderMode mode : kModes) {
        SCOPED_TRACE(std::string(renderModeName(mode)));
        // The reference for the last case is the phantom with that dimension constant (0), unscaled.
        const Volume constBase = transformed(base, [](float x, int k) { return k == 3 ? 0.f : x; });
        for (const Case& c : cases) {
            SCOPED_TRACE(c.name);
            const bool withConst = std::string(c.name).find("constant") != std::string::npos;
            if (withConst && mode == RenderMode::MIP) continue; // mip_dimension 0 is not the constant one: covered below
            renderer.render(sceneOf(ph, withConst ? constBase : base, mode), cam, kSize, kSize);
            const std::vector<float> want = renderer.readFloat();
            renderer.render(sceneOf(ph, transformed(base, c.f), mode), cam, kSize, kSize);
            const std::vector<float> got = renderer.readFloat();
            const test::FloatDiff d = test::compareFloat(got, want, kSize, kSize, 2.0 / 255.0);
            EXPECT_TRUE(std::isfinite(d.maxDiff)) << "NaN/Inf pixel";
            EXPECT_GT(covered(want), kSize * kSize / 10) << "the reference shows too little to compare";
            EXPECT_NEAR(double(covered(got)), double(covered(want)), 0.01 * kSize * kSize) << "lost image";
            EXPECT_LE(d.fractionOver, c.over) << "max |Δ| " << d.maxDiff;
        }
    }
}

// One varying dimension among constant ones (MIP of each: the constant ones are flat grey 0, the
// varying one its own image), with huge and denormal constants.
TEST_P(ExtremeValues, OneVaryingDimensionAmongConstantsInMip) {
    auto ctx = HeadlessContext::create(GetParam());
    Renderer renderer(ctx->limits());
    const Phantom ph = basePhantom();
    const Camera cam = Camera::framing(ph.volume.size());
    const Volume vary = transformed(ph.volume, [](float x, int k) { return k == 1 ? x : 0.f; });
    Scene s = sceneOf(ph, vary, RenderMode::MIP);
    s.settings.mipDimension = 1;
    renderer.render(s, cam, kSize, kSize);
    const std::vector<float> want = renderer.readFloat();
    for (float c : {FLT_MAX, -FLT_MAX, 1e-40f, 1e20f}) {
        SCOPED_TRACE(c);
        const Volume v = transformed(ph.volume, [c](float x, int k) { return k == 1 ? x : c; });
        Scene t = sceneOf(ph, v, RenderMode::MIP);
        t.settings.mipDimension = 1;
        renderer.render(t, cam, kSize, kSize);
        const test::FloatDiff d = test::compareFloat(renderer.readFloat(), want, kSize, kSize, 1.0 / 255.0);
        EXPECT_EQ(d.over, 0u) << "max |Δ| " << d.maxDiff;
        t.settings.mipDimension = 0; // a constant dimension: finite, no NaN
        renderer.render(t, cam, kSize, kSize);
        for (float x : renderer.readFloat()) ASSERT_TRUE(std::isfinite(x));
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, ExtremeValues, ::testing::ValuesIn(test::testBackends()), test::backendTestName);

} // namespace
