// A hidden region (TfRegion::hidden, the editor's Hide and Solo) renders as if it were not in the
// TF at all: in every mode that draws regions the frame with region r hidden equals the frame of
// the TF with r removed (later material ids shift, the matrix moves with them, so the colours are
// the same), and differs visibly from the frame with r shown.
#include "GlTestContext.h"
#include "PhantomScene.h"

#include "core/RenderMode.h"
#include "render/Renderer.h"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace mvr {
namespace {

constexpr int kSize = 64;

int maxDifference(const io::Image8& a, const io::Image8& b) {
    int d = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) d = std::max(d, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return d;
}

using HiddenRegionRender = test::GlContextTest;

TEST_P(HiddenRegionRender, HiddenEqualsRemovedAndDiffersFromShown) {
    Renderer renderer(context().limits());
    Scene scene = test::phantomScene(24, 4, 1);
    const Camera cam = scene.effectiveCamera();
    ASSERT_GE(scene.tf.regionCount(), 3);
    for (const ModeInfo& mode : modeTable()) {
        if (mode.family == ModeFamily::Mip || mode.family == ModeFamily::FullData) continue; // no regions / slow
        scene.settings.mode = mode.mode;
        renderer.render(scene, cam, kSize, kSize);
        const io::Image8 shown = renderer.readImage();
        int visibleSomewhere = 0;
        for (int r = 0; r < scene.tf.regionCount(); ++r) {
            Scene hidden = scene, removed = scene;
            hidden.tf.setRegionHidden(r, true);
            removed.tf.removeRegion(r);
            renderer.render(hidden, cam, kSize, kSize);
            const io::Image8 h = renderer.readImage();
            renderer.render(removed, cam, kSize, kSize);
            const io::Image8 x = renderer.readImage();
            EXPECT_LE(maxDifference(h, x), 1) << mode.name << ", region " << r << " (" << scene.tf.region(r).name << ")";
            visibleSomewhere += maxDifference(h, shown) >= 6;
        }
        // Hiding changes what is rendered (some region is visible in this view).
        EXPECT_GE(visibleSomewhere, 1) << mode.name;
    }
}

INSTANTIATE_TEST_SUITE_P(AnyBackend, HiddenRegionRender, ::testing::Values(test::anyTestBackend()), test::backendTestName);

} // namespace
} // namespace mvr
