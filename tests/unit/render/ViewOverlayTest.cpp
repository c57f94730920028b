// The view overlay's geometry (render/ViewOverlay.h) against glm's own projection of the camera
// (Camera::view / Camera::projection, another code path than the overlay's pixelRay frame), and
// its CPU line drawing.
#include "render/ViewOverlay.h"

#include "core/Phantom.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace mvr {
namespace {

// glm's projection to pixels (x right, y down, pixel i spans [i, i+1]).
glm::dvec2 glmPixel(const Camera& c, const glm::dvec3& p, int w, int h) {
    const glm::dvec3 win = glm::project(p, c.view(), c.projection(double(w) / h), glm::dvec4(0, 0, w, h));
    return {win.x, h - win.y};
}

Camera testCamera() {
    Camera c = phantomCamera(32);
    c.up = glm::normalize(glm::dvec3(0.2, 1.0, -0.1)); // not the world's y: the triad must follow it
    return c;
}

TEST(ViewOverlay, ProjectionIsGlmsProjection) {
    const Camera c = testCamera();
    const int w = 320, h = 200;
    for (int i = 0; i < 50; ++i) {
        const glm::dvec3 p(std::fmod(i * 7.3, 32.0), std::fmod(i * 3.1, 32.0), std::fmod(i * 5.7, 32.0));
        const auto got = projectToPixel(c, p, w, h);
        ASSERT_TRUE(got.has_value());
        const glm::dvec2 want = glmPixel(c, p, w, h);
        EXPECT_NEAR(got->x, want.x, 1e-6) << i;
        EXPECT_NEAR(got->y, want.y, 1e-6) << i;
    }
    // Behind the eye: nothing.
    EXPECT_FALSE(projectToPixel(c, c.eye - (c.target - c.eye), w, h).has_value());
}

TEST(ViewOverlay, BoxEdgesJoinTheProjectedCorners) {
    const Camera c = testCamera();
    const int w = 256, h = 256;
    const glm::dvec3 lo(0.0), hi(32.0, 24.0, 16.0);
    const std::vector<OverlaySegment> segs = boxSegments(c, lo, hi, w, h);
    ASSERT_EQ(segs.size(), 12u);
    // Every corner is the end of exactly three edges.
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        const glm::dvec2 want = glmPixel(c, corner, w, h);
        int ends = 0;
        for (const OverlaySegment& s : segs)
            ends += int(glm::distance(s.a, want) < 1e-6) + int(glm::distance(s.b, want) < 1e-6);
        EXPECT_EQ(ends, 3) << "corner " << i;
    }
    for (const OverlaySegment& s : segs) EXPECT_EQ(s.color, kBoxColor);
}

TEST(ViewOverlay, BoxIsCutAtTheNearPlane) {
    Camera c;
    c.eye = {16.0, 16.0, 10.0}; // inside the box, looking along −z
    c.target = {16.0, 16.0, 0.0};
    const std::vector<OverlaySegment> segs = boxSegments(c, glm::dvec3(0.0), glm::dvec3(32.0), 100, 100);
    // The four edges behind the eye's near plane (z = 32 face) are dropped, the four along z are cut.
    EXPECT_EQ(segs.size(), 8u);
    for (const OverlaySegment& s : segs) {
        EXPECT_TRUE(std::isfinite(s.a.x) && std::isfinite(s.a.y) && std::isfinite(s.b.x) && std::isfinite(s.b.y));
    }
}

TEST(ViewOverlay, AxesPointWhereTheCameraProjectsXYZ) {
    const Camera c = testCamera();
    const int w = 300, h = 240;
    const std::vector<OverlaySegment> segs = axesSegments(c, w, h);
    ASSERT_EQ(segs.size(), 3u);
    const glm::dvec2 o = triadOrigin(w, h);
    EXPECT_NEAR(o.x, kTriadMargin + kTriadLength, 1e-12);
    EXPECT_NEAR(o.y, h - kTriadMargin - kTriadLength, 1e-12);
    for (int a = 0; a < 3; ++a) {
        const OverlaySegment* seg = nullptr;
        for (const OverlaySegment& s : segs)
            if (s.color == kAxisColors[a]) seg = &s;
        ASSERT_NE(seg, nullptr) << "axis " << a;
        EXPECT_NEAR(glm::distance(seg->a, o), 0.0, 1e-12);
        // The direction of a small step along the axis at the target, as glm projects it.
        glm::dvec3 e(0.0);
        e[a] = 1e-4;
        const glm::dvec2 want = glmPixel(c, c.target + e, w, h) - glmPixel(c, c.target, w, h);
        const glm::dvec2 got = seg->b - seg->a;
        ASSERT_GT(glm::length(want), 0.0);
        const double cosAngle = glm::dot(glm::normalize(got), glm::normalize(want));
        EXPECT_GT(cosAngle, 0.99999) << "axis " << a;
        EXPECT_LE(glm::length(got), kTriadLength + 1e-9);
    }
}

TEST(ViewOverlay, ClipFaceIsTheRectangleOnTheClipPlane) {
    const Camera c = testCamera();
    RenderSettings s;
    s.clipMin = {0.25, 0.0, 0.5};
    s.clipMax = {1.0, 0.75, 1.0};
    const VolumeSize size{32, 32, 16};
    const int w = 200, h = 200;
    const std::vector<OverlaySegment> segs = clipFaceSegments(c, size, s, {0, false}, w, h);
    ASSERT_EQ(segs.size(), 4u);
    // Its corners: x = 8, y ∈ {0, 24}, z ∈ {8, 16}.
    for (double y : {0.0, 24.0})
        for (double z : {8.0, 16.0}) {
            const glm::dvec2 want = glmPixel(c, {8.0, y, z}, w, h);
            int ends = 0;
            for (const OverlaySegment& g : segs)
                ends += int(glm::distance(g.a, want) < 1e-6) + int(glm::distance(g.b, want) < 1e-6);
            EXPECT_EQ(ends, 2) << y << " " << z;
        }
    for (const OverlaySegment& g : segs) EXPECT_EQ(g.color, kClipOutlineColor);
}

TEST(ViewOverlay, ChangedClipFacesAreTheMovedPlanes) {
    RenderSettings a, b;
    EXPECT_TRUE(changedClipFaces(a, b).empty());
    b.clipMin.y = 0.3;
    b.clipMax.z = 0.6;
    const std::vector<ClipFace> f = changedClipFaces(a, b);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f[0], (ClipFace{1, false}));
    EXPECT_EQ(f[1], (ClipFace{2, true}));
}

TEST(ViewOverlay, SettingsSelectWhatIsDrawn) {
    const Camera c = testCamera();
    RenderSettings s; // both off by default: renders are unchanged
    EXPECT_FALSE(s.showAxes);
    EXPECT_FALSE(s.showBbox);
    EXPECT_TRUE(viewOverlaySegments(c, {32, 32, 32}, s, {}, 100, 100).empty());
    s.showBbox = true;
    EXPECT_EQ(viewOverlaySegments(c, {32, 32, 32}, s, {}, 100, 100).size(), 12u);
    s.showAxes = true;
    EXPECT_EQ(viewOverlaySegments(c, {32, 32, 32}, s, {}, 100, 100).size(), 15u);
    EXPECT_EQ(viewOverlaySegments(c, {32, 32, 32}, s, {{2, true}}, 100, 100).size(), 19u);
}

TEST(ViewOverlay, DrawSegmentsCoversPixelsWithinHalfTheWidth) {
    io::Image8 img;
    img.width = 40;
    img.height = 30;
    img.rgba.assign(std::size_t(img.width * img.height * 4), 0);
    drawSegments(img, {{{5.0, 10.0}, {35.0, 10.0}, kBoxColor}});
    auto at = [&](int x, int y) { return img.rgba.data() + (y * img.width + x) * 4; };
    for (int x = 5; x < 35; ++x) {
        // Centres at y + 0.5 = 9.5 and 10.5 lie within 1 px of the line y = 10.
        for (int y : {9, 10}) {
            EXPECT_EQ(at(x, y)[0], kBoxColor[0]) << x << "," << y;
            EXPECT_EQ(at(x, y)[1], kBoxColor[1]);
            EXPECT_EQ(at(x, y)[3], 255);
        }
        EXPECT_EQ(at(x, 8)[0], 0) << x;
        EXPECT_EQ(at(x, 11)[0], 0) << x;
    }
    EXPECT_EQ(at(2, 10)[0], 0);
    EXPECT_EQ(at(38, 10)[0], 0);
    // Off-image and non-finite segments are clipped, not written out of bounds.
    drawSegments(img, {{{-100.0, -5.0}, {200.0, 500.0}, kBoxColor}, {{NAN, 0.0}, {1.0, 1.0}, kBoxColor}});
}

} // namespace
} // namespace mvr
