// The GPU side of the full-data modes against their CPU twins, on both headless backends: the
// compute-shader sample collector (atlas without bleeding, dispatch limits, SSBO-sized chunks),
// the compositor for `full` and `material-full`, the position field, TF-edit re-composites
// without a new search, progressive steps and view changes during a run.
#include "GlTestContext.h"
#include "PhantomScene.h"

#include "core/Phantom.h"
#include "core/TfTextures.h"
#include "core/derived/VoxelTables.h"
#include "pipeline/ColorRayCompositor.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/MaterialRayCompositor.h"
#include "pipeline/RayPlanner.h"
#include "render/FullDataAtlas.h"
#include "render/FullDataGpuCollector.h"
#include "render/FullDataRenderer.h"
#include "render/PreviewFill.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

using namespace mvr;
using mvr::test::GlContextTest;

namespace {

Scene phantomScene(int n, int dims, std::uint64_t seed = 5) {
    Scene s = test::phantomScene(n, dims, seed, "full-data-test");
    s.settings.mode = RenderMode::Full;
    FullDataParams& f = s.settings.fullData;
    f = FullDataParams::defaults();
    f.backend = AnnBackend::Exact;
    f.k = 4;
    f.fieldFactor = 0;
    f.threads = 2;
    f.indexCache = (std::filesystem::temp_directory_path() / ("mvr-fdr-test-" + std::to_string(::getpid()))).string();
    s.settings.background = {0.1, 0.2, 0.3, 1.0};
    return s;
}

Camera orbitCamera(double n, double az, double dist = 1.7) {
    Camera c;
    c.target = glm::dvec3(n / 2);
    c.eye = c.target + dist * n * glm::dvec3(std::sin(az), 0.5, std::cos(az));
    return c;
}

// Pixel (x, y) of an RGBA32F texture, row 0 = top.
glm::dvec4 texel(const std::vector<float>& gl, int w, int h, int x, int y) {
    const float* p = gl.data() + 4 * (std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x));
    return {p[0], p[1], p[2], p[3]};
}

// The renderer picks CPU compositing on llvmpipe; these tests hold the GPU pass to the CPU
// oracle, so they ask for it explicitly (one test below compares the two paths).
std::unique_ptr<FullDataRenderer> gpuRenderer(const gl::GlLimits& limits) {
    auto r = std::make_unique<FullDataRenderer>(limits);
    r->setProgress({});
    r->setCompositing(FullDataCompositing::Gpu);
    return r;
}

gl::Texture makeTarget(int w, int h) {
    gl::Texture t = gl::Texture::create2D(GL_RGBA32F, w, h);
    t.setFilter(GL_NEAREST, GL_NEAREST);
    return t;
}

glm::dvec4 withBackground(const glm::dvec4& acc, const glm::dvec4& bg) {
    return {acc.r + (1 - acc.a) * bg.r, acc.g + (1 - acc.a) * bg.g, acc.b + (1 - acc.a) * bg.b,
            acc.a + (1 - acc.a) * bg.a};
}

// Compares the GPU image with the CPU compositor over every pixel (background where no ray).
void expectImageMatchesCache(const std::vector<float>& gl, int w, int h, const pipeline::RayCompositor& comp,
                             const pipeline::PositionCache& cache, const glm::dvec4& bg, double tol = 2.0 / 255.0) {
    std::vector<glm::dvec4> want(std::size_t(w) * std::size_t(h), bg);
    for (std::size_t r = 0; r < cache.plan().rays.size(); ++r) {
        const pipeline::PlannedRay& ray = cache.plan().rays[r];
        want[std::size_t(ray.pixel)] = withBackground(comp.composite(ray, cache.rayPositions(r), cache.resolved(r)), bg);
    }
    int bad = 0;
    double worst = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::dvec4 g = texel(gl, w, h, x, y), c = want[std::size_t(y * w + x)];
            double d = 0;
            for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(g[k] - c[k]));
            worst = std::max(worst, d);
            bad += d > tol;
        }
    EXPECT_EQ(bad, 0) << "worst difference " << worst * 255 << "/255";
}

} // namespace

class FullDataGl : public GlContextTest {};

TEST_P(FullDataGl, GpuCollectorMatchesCpuCollectorWithoutBleeding) {
    // D = 9 → 3 bricks (values + weight); a limit of 2 bricks per axis forces a 2-D brick grid, a
    // small row limit forces several dispatches. Rays enter through every face and the mask's
    // silhouette, where bleeding between bricks or a wrong clamp would show first.
    Scene s = phantomScene(12, 9);
    gl::GlLimits limits = context().limits();
    limits.max3DTextureSize = 24;
    FullDataAtlas atlas;
    atlas.update(*s.volume, limits);
    EXPECT_EQ(atlas.layout().bricks, 3);
    EXPECT_EQ(atlas.layout().grid, glm::ivec3(2, 2, 1));
    FullDataGpuCollector gpu(atlas, limits);
    gpu.setMaxRowsPerDispatch(777);
    pipeline::CpuSampleCollector cpu(*s.volume, 2);
    const pipeline::RayPlan plan =
        pipeline::RayPlanner::plan(FullDataRenderer::viewOf(s, orbitCamera(12, 0.7, 1.4), 40, 32));
    std::vector<pipeline::SampleSegment> segs;
    std::int64_t rows = 0;
    for (std::size_t r = 0; r < plan.rays.size(); ++r) {
        // Odd slices of rays, in reverse order: segments need not be whole rays or sorted.
        const std::int32_t n = plan.rays[r].samples, begin = n / 3;
        segs.push_back({std::uint32_t(r), begin, n - begin, rows});
        rows += n - begin;
    }
    std::reverse(segs.begin(), segs.end());
    const int d = s.volume->dims();
    std::vector<float> va(std::size_t(rows) * std::size_t(d), 0.f), vb(va.size(), 0.f);
    std::vector<float> wa(std::size_t(rows), 0.f), wb(wa.size(), 0.f);
    cpu.collect(plan, segs, va.data(), wa.data());
    gpu.collect(plan, segs, vb.data(), wb.data());
    EXPECT_GT(gpu.dispatches(), 3);
    double worstV = 0, worstW = 0;
    for (std::int64_t i = 0; i < rows; ++i) {
        worstW = std::max(worstW, double(std::abs(wa[std::size_t(i)] - wb[std::size_t(i)])));
        if (wa[std::size_t(i)] < 0.01f) continue; // values are 0/0-guarded there
        for (int j = 0; j < d; ++j)
            worstV = std::max(worstV, double(std::abs(va[std::size_t(i * d + j)] - vb[std::size_t(i * d + j)])));
    }
    EXPECT_LT(worstW, 1e-4);
    EXPECT_LT(worstV, 1e-3);
}

TEST_P(FullDataGl, FullModeCompositesTheCacheLikeTheCpuAndReusesItForTfEdits) {
    Scene s = phantomScene(16, 4);
    const int w = 48, h = 40;
    const Camera cam = orbitCamera(16, 0.6);
    gl::Texture target = makeTarget(w, h);
    auto rPtr = gpuRenderer(context().limits());
    FullDataRenderer& r = *rPtr;
    const FullDataFrameInfo first = r.render(s, cam, w, h, target);
    EXPECT_TRUE(first.newRun);
    EXPECT_TRUE(first.done);
    const pipeline::PositionCache& cache = r.pipeline().cache();
    {
        const ColorTfImage tf = rasterizeColorTf(s.tf);
        const pipeline::ColorRayCompositor comp(tf, s.settings.stepSize, s.settings.ertThreshold);
        expectImageMatchesCache(target.download<float>(), w, h, comp, cache, s.settings.background);
    }
    // Colour-only TF edit: no new run, not one sample resolved again (wave ERT is on, but no
    // ray changes opacity), and the image follows the new TF.
    ASSERT_TRUE(s.settings.fullData.waveErt);
    const std::int64_t resolvedBefore = r.pipeline().stats().counts.total();
    for (int i = 0; i < s.tf.regionCount(); ++i) {
        Rgba c = s.tf.region(i).color;
        s.tf.setRegionColor(i, {c.b, c.r, 0.5f * c.g, c.a});
    }
    const FullDataFrameInfo edit = r.render(s, cam, w, h, target);
    EXPECT_FALSE(edit.newRun);
    EXPECT_TRUE(edit.recomposited);
    EXPECT_EQ(r.pipeline().stats().counts.total(), resolvedBefore);
    const ColorTfImage tf2 = rasterizeColorTf(s.tf);
    const pipeline::ColorRayCompositor comp2(tf2, s.settings.stepSize, s.settings.ertThreshold);
    expectImageMatchesCache(target.download<float>(), w, h, comp2, cache, s.settings.background);
    // An opacity edit may resume rays that early ray termination had retired; still no new run.
    for (int i = 0; i < s.tf.regionCount(); ++i) s.tf.setRegionColor(i, {0.9f, 0.1f, 0.6f, 0.05f});
    const FullDataFrameInfo edit2 = r.render(s, cam, w, h, target);
    EXPECT_FALSE(edit2.newRun);
    EXPECT_TRUE(edit2.done);
    const ColorTfImage tf3 = rasterizeColorTf(s.tf);
    const pipeline::ColorRayCompositor comp3(tf3, s.settings.stepSize, s.settings.ertThreshold);
    expectImageMatchesCache(target.download<float>(), w, h, comp3, cache, s.settings.background);
    // A camera change starts a new run.
    EXPECT_TRUE(r.render(s, orbitCamera(16, 0.9), w, h, target).newRun);
}

TEST_P(FullDataGl, MaterialFullCompositesWithClutterRemoval) {
    Scene s = phantomScene(16, 4);
    s.settings.mode = RenderMode::MaterialFull;
    s.settings.clutterRemoval = true;
    const int w = 40, h = 40;
    const Camera cam = orbitCamera(16, 2.0);
    gl::Texture target = makeTarget(w, h);
    auto rPtr = gpuRenderer(context().limits());
    FullDataRenderer& r = *rPtr;
    r.render(s, cam, w, h, target);
    const MaterialIdImage ids = rasterizeMaterialIds(s.tf);
    const TransitionImage tr = rasterizeTransitions(s.tf);
    const std::vector<std::uint8_t> voxels = materialVolume(*s.volume, *s.embedding, ids);
    const pipeline::MaterialRayCompositor on(ids, tr, voxels, s.volume->size(), true, s.settings.stepSize,
                                             s.settings.ertThreshold);
    const std::vector<float> withClutter = target.download<float>();
    expectImageMatchesCache(withClutter, w, h, on, r.pipeline().cache(), s.settings.background);
    // Clutter removal is a real switch in material-full (docs/decisions.md D14): toggling it
    // re-composites (no new run) and changes the image on this noisy phantom.
    s.settings.clutterRemoval = false;
    const FullDataFrameInfo off = r.render(s, cam, w, h, target);
    EXPECT_FALSE(off.newRun);
    const pipeline::MaterialRayCompositor offc(ids, tr, voxels, s.volume->size(), false, s.settings.stepSize,
                                               s.settings.ertThreshold);
    const std::vector<float> without = target.download<float>();
    expectImageMatchesCache(without, w, h, offc, r.pipeline().cache(), s.settings.background);
    EXPECT_NE(withClutter, without);
}

TEST_P(FullDataGl, ProgressiveStepsEndWithTheHeadlessImageAndSurviveAResize) {
    Scene s = phantomScene(14, 4);
    s.settings.fullData.memoryBudgetMB = 1;
    const Camera cam = orbitCamera(14, 1.2);
    auto refPtr = gpuRenderer(context().limits());
    FullDataRenderer& ref = *refPtr;
    ref.pipeline().setMaxPositionBytes(8 * 500);
    gl::Texture small = makeTarget(20, 16);
    ref.render(s, cam, 20, 16, small);
    const std::vector<float> want = small.download<float>();

    auto rPtr = gpuRenderer(context().limits());
    FullDataRenderer& r = *rPtr;
    r.pipeline().setMaxPositionBytes(8 * 500);
    gl::Texture big = makeTarget(36, 30);
    FullDataFrameInfo i = r.renderStep(s, cam, 36, 30, big);
    EXPECT_TRUE(i.newRun);
    EXPECT_FALSE(i.done);
    i = r.renderStep(s, cam, 36, 30, big);
    EXPECT_FALSE(i.done);
    // Resize mid-run (docs/decisions.md D9): a fresh plan for the new size.
    gl::Texture small2 = makeTarget(20, 16);
    int steps = 0;
    do {
        i = r.renderStep(s, cam, 20, 16, small2);
        if (steps == 0) {
            EXPECT_TRUE(i.newRun);
        }
        ++steps;
    } while (!i.done && steps < 10000);
    EXPECT_GT(steps, 2);
    EXPECT_EQ(small2.download<float>(), want);
}

TEST_P(FullDataGl, GpuCollectorGivesTheSameImage) {
    Scene s = phantomScene(14, 6);
    const Camera cam = orbitCamera(14, 0.4);
    gl::Texture a = makeTarget(32, 28), b = makeTarget(32, 28);
    auto cpuPtr = gpuRenderer(context().limits()), gpuPtr = gpuRenderer(context().limits());
    FullDataRenderer &cpu = *cpuPtr, &gpu = *gpuPtr;
    gpu.setCollector(FullDataCollector::Gpu);
    cpu.render(s, cam, 32, 28, a);
    gpu.render(s, cam, 32, 28, b);
    const std::vector<float> ia = a.download<float>(), ib = b.download<float>();
    int over = 0;
    for (std::size_t i = 0; i < ia.size(); ++i) over += std::abs(ia[i] - ib[i]) > 2.0 / 255.0;
    // Float differences can flip an exact tie between two neighbours; allow a handful of pixels.
    EXPECT_LE(over, int(ia.size() / 4 / 100));
}

TEST_P(FullDataGl, FieldModeRendersTheFieldAlongTheRays) {
    Scene s = phantomScene(10, 4);
    s.settings.fullData.fieldFactor = 2;
    const int w = 32, h = 32;
    const Camera cam = orbitCamera(10, 0.8);
    gl::Texture target = makeTarget(w, h);
    auto rPtr = gpuRenderer(context().limits());
    FullDataRenderer& r = *rPtr;
    const FullDataFrameInfo i = r.render(s, cam, w, h, target);
    EXPECT_TRUE(i.field);
    EXPECT_TRUE(r.field().valid());
    // CPU: the field sampled at every planned sample, composited like `full`.
    const pipeline::RayPlan plan = pipeline::RayPlanner::plan(FullDataRenderer::viewOf(s, cam, w, h));
    std::vector<glm::vec2> pos(std::size_t(plan.totalSamples));
    for (const pipeline::PlannedRay& ray : plan.rays)
        for (std::int32_t k = 0; k < ray.samples; ++k)
            pos[std::size_t(ray.firstSample + k)] = r.field().positionAt(ray.samplePosition(k, plan.view.step));
    const ColorTfImage tf = rasterizeColorTf(s.tf);
    const pipeline::ColorRayCompositor comp(tf, s.settings.stepSize, s.settings.ertThreshold);
    const std::vector<float> gl = target.download<float>();
    int bad = 0;
    for (const pipeline::PlannedRay& ray : plan.rays) {
        const glm::dvec4 want = withBackground(comp.composite(ray, pos.data() + ray.firstSample, ray.samples),
                                               s.settings.background);
        const glm::dvec4 got = texel(gl, w, h, ray.pixel % w, ray.pixel / w);
        for (int k = 0; k < 4; ++k) bad += std::abs(want[k] - got[k]) > 2.0 / 255.0;
    }
    EXPECT_LE(bad, 2);
    // A second frame from another camera costs no search (the field is camera-independent).
    const FullDataFrameInfo j = r.render(s, orbitCamera(10, 2.0), w, h, target);
    EXPECT_FALSE(j.newRun);
    EXPECT_EQ(j.fieldBuildMs, 0.0);
    // material-full from the same field: the two-step compositing of the field's positions.
    s.settings.mode = RenderMode::MaterialFull;
    s.settings.clutterRemoval = true;
    const FullDataFrameInfo m = r.render(s, cam, w, h, target);
    EXPECT_TRUE(m.field);
    EXPECT_FALSE(m.newRun);
    const MaterialIdImage ids = rasterizeMaterialIds(s.tf);
    const TransitionImage tr = rasterizeTransitions(s.tf);
    const std::vector<std::uint8_t> voxels = materialVolume(*s.volume, *s.embedding, ids);
    const pipeline::MaterialRayCompositor mc(ids, tr, voxels, s.volume->size(), true, s.settings.stepSize,
                                             s.settings.ertThreshold);
    const std::vector<float> mgl = target.download<float>();
    int mbad = 0;
    for (const pipeline::PlannedRay& ray : plan.rays) {
        const glm::dvec4 want = withBackground(mc.composite(ray, pos.data() + ray.firstSample, ray.samples),
                                               s.settings.background);
        const glm::dvec4 got = texel(mgl, w, h, ray.pixel % w, ray.pixel / w);
        for (int k = 0; k < 4; ++k) mbad += std::abs(want[k] - got[k]) > 2.0 / 255.0;
    }
    EXPECT_LE(mbad, 4);
}

TEST_P(FullDataGl, EmptyViewIsBackground) {
    Scene s = phantomScene(8, 2);
    Camera cam = orbitCamera(8, 0.3);
    cam.target = cam.eye + (cam.eye - cam.target); // looking away
    gl::Texture target = makeTarget(16, 16);
    auto rPtr = gpuRenderer(context().limits());
    FullDataRenderer& r = *rPtr;
    const FullDataFrameInfo i = r.render(s, cam, 16, 16, target);
    EXPECT_TRUE(i.done);
    const std::vector<float> img = target.download<float>();
    for (std::size_t p = 0; p < img.size(); p += 4) {
        EXPECT_FLOAT_EQ(img[p + 0], 0.1f);
        EXPECT_FLOAT_EQ(img[p + 2], 0.3f);
    }
}

TEST_P(FullDataGl, CpuAndGpuCompositingGiveTheSameImage) {
    Scene s = phantomScene(14, 4);
    const Camera cam = orbitCamera(14, 0.9);
    for (RenderMode mode : {RenderMode::Full, RenderMode::MaterialFull}) {
        s.settings.mode = mode;
        s.settings.clutterRemoval = mode == RenderMode::MaterialFull;
        gl::Texture a = makeTarget(30, 26), b = makeTarget(30, 26);
        auto gpu = gpuRenderer(context().limits());
        auto cpu = gpuRenderer(context().limits());
        cpu->setCompositing(FullDataCompositing::Cpu);
        EXPECT_FALSE(gpu->compositesOnCpu());
        EXPECT_TRUE(cpu->compositesOnCpu());
        gpu->render(s, cam, 30, 26, a);
        cpu->render(s, cam, 30, 26, b);
        const std::vector<float> ia = a.download<float>(), ib = b.download<float>();
        double worst = 0;
        for (std::size_t i = 0; i < ia.size(); ++i) worst = std::max(worst, double(std::abs(ia[i] - ib[i])));
        EXPECT_LT(worst, 2.0 / 255.0) << renderModeName(mode);
        // A TF edit re-composites on either path without a new run.
        TransferFunction tf = s.tf;
        Scene edited = s;
        for (int i = 0; i < edited.tf.regionCount(); ++i) edited.tf.setRegionColor(i, {0.2f, 0.9f, 0.4f, 0.3f});
        edited.tf.setTransition(1, 1, {0.9f, 0.9f, 0.1f, 0.2f});
        EXPECT_FALSE(gpu->render(edited, cam, 30, 26, a).newRun);
        EXPECT_FALSE(cpu->render(edited, cam, 30, 26, b).newRun);
        const std::vector<float> ea = a.download<float>(), eb = b.download<float>();
        worst = 0;
        for (std::size_t i = 0; i < ea.size(); ++i) worst = std::max(worst, double(std::abs(ea[i] - eb[i])));
        EXPECT_LT(worst, 2.0 / 255.0) << renderModeName(mode) << " after a TF edit";
        EXPECT_NE(ea, ia);
    }
}

// CPU compositing keeps per-region colour weights (pipeline/ColorBasis.h): a colour-only edit is
// a weighted sum per pixel, and every image equals a fresh composite of the edited TF.
TEST_P(FullDataGl, ColourOnlyEditsAreWeightedSumsAndEqualAFreshComposite) {
    Scene s = phantomScene(16, 4);
    ASSERT_GT(s.tf.regionCount(), 3); // more than one basis pass
    const int w = 40, h = 36;
    const Camera cam = orbitCamera(16, 0.7);
    gl::Texture target = makeTarget(w, h);
    auto r = gpuRenderer(context().limits());
    r->setCompositing(FullDataCompositing::Cpu);
    const FullDataFrameInfo first = r->render(s, cam, w, h, target);
    ASSERT_TRUE(first.done);
    EXPECT_GT(first.basisBatches, 0u);
    const pipeline::PositionCache& cache = r->pipeline().cache();
    auto expectFresh = [&](const char* what) {
        SCOPED_TRACE(what);
        const ColorTfImage tf = rasterizeColorTf(s.tf);
        const pipeline::ColorRayCompositor comp(tf, s.settings.stepSize, s.settings.ertThreshold);
        expectImageMatchesCache(target.download<float>(), w, h, comp, cache, s.settings.background, 1e-5);
    };
    expectFresh("first frame");
    // Colours only (alphas kept): no weights recomposited.
    for (int i = 0; i < s.tf.regionCount(); ++i) {
        const Rgba c = s.tf.region(i).color;
        s.tf.setRegionColor(i, {c.g, 1.f - c.r, 0.3f + 0.5f * c.b, c.a});
        const FullDataFrameInfo e = r->render(s, cam, w, h, target);
        EXPECT_FALSE(e.newRun);
        EXPECT_GT(e.compositedBatches, 0u);
        EXPECT_EQ(e.basisBatches, 0u) << "region " << i;
        expectFresh("colour edit");
    }
    // The same alphas but another geometry: the basis changed, so the weights are composited anew.
    TfRegion moved = s.tf.region(0);
    moved.rectMin += glm::dvec2(0.03, -0.02);
    moved.rectMax += glm::dvec2(0.03, -0.02);
    for (glm::dvec2& p : moved.polygon) p += glm::dvec2(0.03, -0.02);
    s.tf.setRegion(0, moved);
    const FullDataFrameInfo g = r->render(s, cam, w, h, target);
    EXPECT_GT(g.basisBatches, 0u);
    expectFresh("geometry edit");
    // An opacity edit: composited anew too.
    Rgba c0 = s.tf.region(1).color;
    c0.a *= 0.5f;
    s.tf.setRegionColor(1, c0);
    EXPECT_GT(r->render(s, cam, w, h, target).basisBatches, 0u);
    expectFresh("opacity edit");
    // A new ERT threshold: the weights hold early termination, so they are composited anew.
    s.settings.ertThreshold = 0.5;
    EXPECT_GT(r->render(s, cam, w, h, target).basisBatches, 0u);
    expectFresh("ERT threshold edit");
    // A new view with the same TF (more rays, as many batches): the weights are composited anew
    // for the new rays, never read from the old run's.
    const Camera closer = orbitCamera(16, 0.7, 1.2);
    const FullDataFrameInfo v = r->render(s, closer, w, h, target);
    EXPECT_TRUE(v.newRun);
    EXPECT_GT(v.basisBatches, 0u);
    const ColorTfImage tfNow = rasterizeColorTf(s.tf);
    const pipeline::ColorRayCompositor compNow(tfNow, s.settings.stepSize, s.settings.ertThreshold);
    expectImageMatchesCache(target.download<float>(), w, h, compNow, r->pipeline().cache(), s.settings.background, 1e-5);
}

TEST_P(FullDataGl, RendererRunsBothFullModesHeadlessAndProgressively) {
    Scene s = phantomScene(12, 4);
    s.settings.fullData.memoryBudgetMB = 1;
    const Camera cam = orbitCamera(12, 0.5);
    for (RenderMode mode : {RenderMode::Full, RenderMode::MaterialFull}) {
        s.settings.mode = mode;
        Renderer headless(context().limits()), progressive(context().limits());
        headless.fullData().setProgress({});
        progressive.fullData().setProgress({});
        progressive.fullData().pipeline().setMaxPositionBytes(8 * 400);
        headless.render(s, cam, 24, 20);
        const std::vector<float> want = headless.readFloat();
        bool done = false;
        int frames = 0;
        while (!done && frames < 10000) {
            progressive.renderStep(s, cam, 24, 20, &done);
            ++frames;
        }
        EXPECT_GT(frames, 1) << renderModeName(mode);
        EXPECT_EQ(progressive.readFloat(), want) << renderModeName(mode);
        double lit = 0;
        for (std::size_t i = 0; i < want.size(); i += 4) lit += std::abs(want[i] - 0.1f) + std::abs(want[i + 2] - 0.3f);
        EXPECT_GT(lit, 0.5) << renderModeName(mode) << ": nothing but background";
    }
}

// One Renderer serves every mode (the studio's): after another mode drew into the shared target, a
// full-data frame of the cached view must show its own image again (it showed the other mode's).
TEST_P(FullDataGl, AnotherModeInBetweenDoesNotLeaveItsImage) {
    Scene s = phantomScene(12, 4);
    const Camera cam = orbitCamera(12, 0.5);
    for (RenderMode mode : {RenderMode::Full, RenderMode::MaterialFull}) {
        for (FullDataCompositing path : {FullDataCompositing::Gpu, FullDataCompositing::Cpu}) {
            Renderer r(context().limits());
            r.fullData().setProgress({});
            r.fullData().setCompositing(path);
            s.settings.mode = mode;
            r.render(s, cam, 24, 20);
            const std::vector<float> full = r.readFloat();
            Scene other = s;
            other.settings.mode = RenderMode::NN;
            r.render(other, cam, 24, 20);
            ASSERT_NE(r.readFloat(), full);
            r.render(s, cam, 24, 20);
            EXPECT_EQ(r.readFloat(), full) << renderModeName(mode) << (path == FullDataCompositing::Cpu ? " cpu" : " gpu");
        }
    }
}

// releaseGl() keeps the position cache; rendering the same view again re-creates the GL side
// (before: the per-batch tables stayed empty and were indexed out of bounds).
TEST_P(FullDataGl, ReleaseGlThenTheSameViewRendersTheSameImageFromTheCache) {
    Scene s = phantomScene(12, 4);
    const Camera cam = orbitCamera(12, 0.5);
    for (RenderMode mode : {RenderMode::Full, RenderMode::MaterialFull}) {
        for (bool gpuCollect : {false, true}) {
            s.settings.mode = mode;
            Renderer r(context().limits());
            r.fullData().setProgress({});
            if (gpuCollect) r.fullData().setCollector(FullDataCollector::Gpu);
            r.render(s, cam, 24, 20);
            const std::vector<float> first = r.readFloat();
            r.releaseGl();
            r.render(s, cam, 24, 20);
            EXPECT_EQ(r.readFloat(), first) << renderModeName(mode) << (gpuCollect ? " gpu" : " cpu");
        }
    }
}

// An unfinished run: pixels whose rays have nothing resolved show their block corner's colour
// (PreviewFill.h) on both paths; the CPU fill of the cache's composite is the oracle of both.
TEST_P(FullDataGl, UnfinishedRunsShowTheBlockCornersOfPixelsStillWaiting) {
    Scene s = phantomScene(14, 4);
    s.settings.fullData.memoryBudgetMB = 1;
    const Camera cam = orbitCamera(14, 0.7);
    const int w = 40, h = 32;
    auto gpu = gpuRenderer(context().limits()), cpu = gpuRenderer(context().limits());
    cpu->setCompositing(FullDataCompositing::Cpu);
    gpu->pipeline().setMaxPositionBytes(8 * 400);
    cpu->pipeline().setMaxPositionBytes(8 * 400);
    gl::Texture a = makeTarget(w, h), b = makeTarget(w, h);
    const FullDataFrameInfo ia = gpu->renderStep(s, cam, w, h, a);
    const FullDataFrameInfo ib = cpu->renderStep(s, cam, w, h, b);
    ASSERT_FALSE(ia.done);
    EXPECT_TRUE(ia.previewFilled);
    EXPECT_TRUE(ib.previewFilled);

    const pipeline::PositionCache& cache = gpu->pipeline().cache();
    const glm::dvec4 bg = s.settings.background;
    const ColorTfImage tf = rasterizeColorTf(s.tf);
    const pipeline::ColorRayCompositor comp(tf, s.settings.stepSize, s.settings.ertThreshold);
    std::vector<float> want(std::size_t(w) * std::size_t(h) * 4);
    for (std::size_t i = 0; i < want.size(); i += 4)
        for (int k = 0; k < 4; ++k) want[i + std::size_t(k)] = float(bg[k]);
    for (std::size_t r = 0; r < cache.plan().rays.size(); ++r) {
        const pipeline::PlannedRay& ray = cache.plan().rays[r];
        const glm::dvec4 c = withBackground(comp.composite(ray, cache.rayPositions(r), cache.resolved(r)), bg);
        float* o = want.data() + 4 * (std::size_t(h - 1 - ray.pixel / w) * std::size_t(w) + std::size_t(ray.pixel % w));
        for (int k = 0; k < 4; ++k) o[k] = float(c[k]);
    }
    const std::vector<float> unfilled = want;
    const std::vector<std::uint8_t> pending = pendingPixels(cache, w, h);
    ASSERT_FALSE(pending.empty());
    fillPendingPixels(want.data(), w, h, pending);
    std::int64_t changed = 0;
    for (std::size_t i = 0; i < want.size(); ++i) changed += want[i] != unfilled[i];
    EXPECT_GT(changed, 0) << "the fill changed nothing";
    for (const auto* img : {&a, &b}) {
        const std::vector<float> got = img->download<float>();
        double worst = 0;
        for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, double(std::abs(got[i] - want[i])));
        EXPECT_LT(worst, 2.0 / 255.0) << (img == &a ? "GPU path" : "CPU path");
    }
    // Finished, nothing is filled any more: the image equals a headless render.
    auto ref = gpuRenderer(context().limits());
    gl::Texture c = makeTarget(w, h);
    ref->render(s, cam, w, h, c);
    FullDataFrameInfo i = ia;
    int steps = 0;
    while (!i.done && ++steps < 10000) i = gpu->renderStep(s, cam, w, h, a);
    EXPECT_FALSE(i.previewFilled);
    EXPECT_EQ(a.download<float>(), c.download<float>());
}

TEST(PreviewFill, PendingPixelsTakeTheirNearestResolvedBlockCorner) {
    const int w = 19, h = 13; // not multiples of 8: blocks cut by the border
    std::vector<float> img(std::size_t(w) * std::size_t(h) * 4);
    auto at = [&](int x, int y) { return img.data() + 4 * (std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < 4; ++k) at(x, y)[k] = float(1000 * y + 10 * x + k);
    const std::vector<float> before = img;
    auto was = [&](int x, int y, int k) { return before[4 * (std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) + std::size_t(k)]; };
    // Resolved: the 4×4 corners (x, y multiples of 4) everywhere, and the 2×2 corners in the left half.
    std::vector<std::uint8_t> pending(std::size_t(w) * std::size_t(h), 1);
    auto resolved = [&](int x, int y) { return (x % 4 == 0 && y % 4 == 0) || (x < 8 && x % 2 == 0 && y % 2 == 0); };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (resolved(x, y)) pending[std::size_t(y * w + x)] = 0;
    fillPendingPixels(img.data(), w, h, pending);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int fx = x, fy = y; // expected source
            if (!resolved(x, y)) {
                if (resolved(x & ~1, y & ~1) && !((x & ~1) == x && (y & ~1) == y)) fx = x & ~1, fy = y & ~1;
                else fx = x & ~3, fy = y & ~3;
            }
            for (int k = 0; k < 4; ++k) ASSERT_EQ(at(x, y)[k], was(fx, fy, k)) << x << "," << y;
        }
    // Nothing pending: nothing changes; an empty mask means none.
    std::vector<float> copy = before;
    fillPendingPixels(copy.data(), w, h, {});
    EXPECT_EQ(copy, before);
}

MVR_INSTANTIATE_FOR_BACKENDS(FullDataGl);
