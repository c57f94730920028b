// Default transfer functions show structure (an outer cluster must not hide the rest): in the
// default scene of the phantom, of each committed real scene (written by mvr-datasets realdata
// with default_tf.py) and of two layered scenes (tests/render/data/layered, default_tf.py's TF on
// a layered slab and nested shells), in every mode that draws regions, at least two regions each
// colour ≥ 2 % of the object's pixels.
//
// "Region r colours pixel p": r is the region whose removal changes p the most, by at least
// 6/255 in some channel. Removing r makes it invisible without reclassifying anything: in the
// basic modes its colour gets alpha 0, in the material modes every transition *into* r (the cells
// that carry r's colour: air → r, a → r and r's interior) does (the region itself stays: it
// defines the material IDs). The object's pixels are those whose ray meets an unmasked
// voxel (common/Silhouette.h). MIP draws no regions and is left out.
#include "GlTestContext.h"
#include "common/Silhouette.h"

#include "core/Phantom.h"
#include "core/RenderMode.h"
#include "core/Scene.h"
#include "render/Renderer.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace mvr {
namespace {

constexpr int kSize = 96;
constexpr int kVisible = 6;         // /255: a change a person sees
constexpr double kMinShare = 0.02;  // of the object's pixels

TransferFunction withoutRegion(const TransferFunction& tf, int r, bool material) {
    TransferFunction t = tf;
    if (!material) {
        Rgba c = t.region(r).color;
        c.a = 0.f;
        t.setRegionColor(r, c);
        return t;
    }
    for (int from = 0; from <= t.regionCount(); ++from) {
        Rgba cell = t.transitions().at(from, r + 1);
        cell.a = 0.f;
        t.setTransition(from, r + 1, cell);
    }
    return t;
}

struct Shares {
    std::vector<double> share; // per region, of the object's pixels
    std::int64_t objectPixels = 0;
};

Shares regionShares(Renderer& renderer, const Scene& scene) {
    const Camera cam = scene.effectiveCamera();
    const test::Silhouette obj = test::silhouette(*scene.volume, cam, kSize, kSize);
    renderer.render(scene, cam, kSize, kSize);
    const io::Image8 base = renderer.readImage();
    const int m = scene.tf.regionCount();
    std::vector<std::vector<int>> delta(static_cast<std::size_t>(m));
    for (int r = 0; r < m; ++r) {
        Scene s = scene;
        s.tf = withoutRegion(scene.tf, r, isMaterialMode(scene.settings.mode));
        renderer.render(s, cam, kSize, kSize);
        const io::Image8 img = renderer.readImage();
        auto& d = delta[std::size_t(r)];
        d.assign(std::size_t(kSize) * kSize, 0);
        for (std::size_t p = 0; p < d.size(); ++p)
            for (int ch = 0; ch < 4; ++ch)
                d[p] = std::max(d[p], std::abs(int(base.rgba[p * 4 + ch]) - int(img.rgba[p * 4 + ch])));
    }
    Shares out;
    out.share.assign(std::size_t(m), 0.0);
    out.objectPixels = obj.count;
    for (std::size_t p = 0; p < obj.hit.size(); ++p) {
        if (!obj.hit[p]) continue;
        int best = -1, bestDelta = kVisible - 1;
        for (int r = 0; r < m; ++r)
            if (delta[std::size_t(r)][p] > bestDelta) best = r, bestDelta = delta[std::size_t(r)][p];
        if (best >= 0) out.share[std::size_t(best)] += 1.0;
    }
    for (double& v : out.share) v /= double(std::max<std::int64_t>(obj.count, 1));
    return out;
}

std::vector<Scene> defaultScenes() {
    std::vector<Scene> out;
    PhantomParams p; // what `mvr phantom` writes, at a size the test renders quickly
    p.size = 32;
    p.dims = 4;
    p.seed = 1;
    out.push_back(makePhantomScene(makePhantom(p)));
    for (const char* name : {"small_64D", "small_101D", "fmri1"})
        out.push_back(loadScene(std::string(MVR_SOURCE_DIR) + "/tests/render/data/realdata/" + name + "/scene.json"));
    // Layered and nested clusters (mvr_datasets/layered.py, default_tf.py's TF): a slab whose
    // lowest levels are their own cluster, and an onion of three nested shells.
    for (const char* name : {"slab", "onion"})
        out.push_back(loadScene(std::string(MVR_SOURCE_DIR) + "/tests/render/data/layered/" + name + "/scene.json"));
    return out;
}

using DefaultTfVisibility = test::GlContextTest;

TEST_P(DefaultTfVisibility, TwoRegionsEachColourTwoPercentInEveryMode) {
    const HeadlessContext& ctx = context();
    Renderer renderer(ctx.limits());
    for (Scene scene : defaultScenes()) {
        for (const ModeInfo& mode : modeTable()) {
            if (mode.family == ModeFamily::Mip) continue; // no regions
            scene.settings.mode = mode.mode;
            const Shares sh = regionShares(renderer, scene);
            ASSERT_GT(sh.objectPixels, kSize * kSize / 10) << scene.name;
            int shown = 0;
            std::string list;
            for (int r = 0; r < scene.tf.regionCount(); ++r) {
                if (sh.share[std::size_t(r)] >= kMinShare) ++shown;
                list += " " + scene.tf.region(r).name + "=" + std::to_string(int(100.0 * sh.share[std::size_t(r)])) + "%";
            }
            EXPECT_GE(shown, 2) << scene.name << " in " << mode.name << ": regions colouring the object:" << list;
            std::printf("%-48.48s %-18s%s\n", scene.name.c_str(), std::string(mode.name).c_str(), list.c_str());
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AnyBackend, DefaultTfVisibility, ::testing::Values(test::anyTestBackend()),
                         test::backendTestName);

} // namespace
} // namespace mvr
