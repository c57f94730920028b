// The default camera and the view presets (core/CameraFraming.cpp), checked on the image: the
// silhouette of the drawn voxels is found by marching every pixel's ray (Camera::pixelRay, the
// renderer's ray) through the voxel grid, independently of how the fit computes its distance.
// Rules: nothing of the object is cut off by the image border, and the object fills ≥ 70 % of
// the image along its limiting side (so also ≥ 70 % of the shorter image side), at 1:1, 2:1 and
// 1:2, for the phantom (masked), the committed real scenes and a 100×100×8 slab.
#include "core/Camera.h"
#include "core/Phantom.h"
#include "core/Scene.h"
#include "common/Silhouette.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace mvr;

namespace {

using test::Silhouette;
using test::silhouette;

// The fit rule on one image; `what` names the case in failures.
void expectFitted(const Volume& v, const Camera& c, int w, int h, const std::string& what) {
    const Silhouette s = silhouette(v, c, w, h);
    ASSERT_GE(s.x1, 0) << what << ": nothing of the object is in the image";
    const double fw = double(s.x1 - s.x0 + 1) / w, fh = double(s.y1 - s.y0 + 1) / h;
    EXPECT_FALSE(s.touchesBorder) << what << ": the object is cut off by the image border";
    EXPECT_GE(std::max(fw, fh), 0.7) << what << ": the object spans " << fw << " of the width and " << fh
                                     << " of the height";
    EXPECT_GE(std::max(s.x1 - s.x0 + 1, s.y1 - s.y0 + 1), 0.7 * std::min(w, h)) << what;
    // Centred: the margins left and right (top and bottom) differ by at most 10 % of the side.
    EXPECT_LE(std::abs(s.x0 - (w - 1 - s.x1)), 0.1 * w) << what;
    EXPECT_LE(std::abs(s.y0 - (h - 1 - s.y1)), 0.1 * h) << what;
}

struct Subject {
    std::string name;
    std::shared_ptr<const Volume> volume;
};

std::vector<Subject> subjects() {
    std::vector<Subject> out;
    PhantomParams p;
    p.size = 32;
    p.dims = 2;
    out.push_back({"phantom-32", std::make_shared<Volume>(makePhantom(p).volume)});
    for (const char* name : {"small_64D", "small_101D", "fmri1"}) {
        const Scene s = loadScene(std::string(MVR_SOURCE_DIR) + "/tests/render/data/realdata/" + name + "/scene.json");
        out.push_back({name, s.volume});
    }
    out.push_back({"slab-100x100x8", std::make_shared<Volume>(VolumeSize{100, 100, 8}, 1,
                                                              std::vector<float>(100 * 100 * 8, 0.f))});
    return out;
}

constexpr int kSizes[3][2] = {{96, 96}, {192, 96}, {96, 192}}; // 1:1, 2:1, 1:2

} // namespace

TEST(Framing, DefaultCameraFitsEveryAspect) {
    for (const Subject& s : subjects())
        for (const auto& wh : kSizes) {
            Scene scene;
            scene.volume = s.volume;
            const Camera c = scene.effectiveCamera(double(wh[0]) / wh[1]);
            expectFitted(*s.volume, c, wh[0], wh[1], s.name + " " + std::to_string(wh[0]) + "x" + std::to_string(wh[1]));
        }
}

TEST(Framing, DefaultIsAnObliqueThreeQuarterView) {
    const Camera c = Camera::framing(VolumeSize{100, 100, 8});
    const glm::dvec3 back = glm::normalize(c.eye - c.target);
    // Three faces visible: the eye is off every axis plane by more than 15°.
    for (int a = 0; a < 3; ++a) EXPECT_GT(back[a], std::sin(glm::radians(15.0))) << "axis " << a;
    // The angles of ViewAngles{}: azimuth 35°, elevation 25°.
    EXPECT_NEAR(std::asin(back.y), glm::radians(25.0), 1e-9);
    EXPECT_NEAR(std::atan2(back.x, back.z), glm::radians(35.0), 1e-9);
}

TEST(Framing, PresetsLookAlongTheirAxisAndFit) {
    const auto all = subjects();
    const Subject& s = all.front(); // the phantom: masked, so the fit is of the object, not the box
    const glm::dvec3 axis[] = {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (ViewPreset p : kViewPresets) {
        ASSERT_EQ(parseViewPreset(viewPresetName(p)), p);
        const Camera c = Camera::fitted(framingPoints(*s.volume), viewPresetAngles(p), 2.0);
        EXPECT_NO_THROW(c.validate());
        const glm::dvec3 back = glm::normalize(c.eye - c.target);
        if (p != ViewPreset::Iso) {
            EXPECT_NEAR(glm::dot(back, axis[int(p)]), 1.0, 1e-9) << viewPresetName(p);
        }
        expectFitted(*s.volume, c, 192, 96, "phantom view " + std::string(viewPresetName(p)));
    }
    EXPECT_FALSE(parseViewPreset("x").has_value());
    EXPECT_EQ(viewPresetChoices(), "iso|+x|-x|+y|-y|+z|-z");
}

TEST(Framing, ZoomAndRefitKeepTheDirection) {
    const std::vector<glm::dvec3> pts = framingPoints(VolumeSize{40, 20, 10});
    const Camera a = Camera::fitted(pts, {10.0, 20.0}, 1.0);
    const Camera b = Camera::fitted(pts, {10.0, 20.0}, 1.0, 2.0);
    EXPECT_NEAR(glm::length(b.eye - b.target), 0.5 * glm::length(a.eye - a.target), 1e-9);
    // A camera moved away along its axis refits to the same view.
    Camera far = a;
    far.eye = a.target + 3.0 * (a.eye - a.target);
    const Camera back = far.refitted(pts, 1.0);
    EXPECT_LT(glm::length(back.eye - a.eye), 1e-6);
    EXPECT_LT(glm::length(back.target - a.target), 1e-6);
}

TEST(Framing, MaskedPointsAreTheObjectsHull) {
    // One unmasked voxel at (2, 3, 4): its 8 corners (each row contributes first = last).
    std::vector<std::uint8_t> mask(5 * 6 * 7, 1);
    Volume v({5, 6, 7}, 1, std::vector<float>(5 * 6 * 7, 0.f));
    mask[std::size_t(v.index(2, 3, 4))] = 0;
    v.setMask(mask);
    std::vector<glm::dvec3> pts = framingPoints(v);
    ASSERT_EQ(pts.size(), 8u);
    for (const auto& p : pts) {
        EXPECT_TRUE(p.x == 2 || p.x == 3);
        EXPECT_TRUE(p.y == 3 || p.y == 4);
        EXPECT_TRUE(p.z == 4 || p.z == 5);
    }
    // Everything masked: nothing to fit, the framing falls back to the box.
    v.setMask(std::vector<std::uint8_t>(5 * 6 * 7, 1));
    EXPECT_TRUE(framingPoints(v).empty());
    EXPECT_NO_THROW(Camera::framing(v).validate());
}
