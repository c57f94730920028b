#include "core/Camera.h"
#include "core/Error.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using namespace mvr;

namespace {
void expectNear(const glm::dvec3& a, const glm::dvec3& b, double eps = 1e-9) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}
// A trackball at the centre of a W×H×Z box, looking from +z at distance 2·W (the pre-fit reset;
// the tests below measure motions from it).
TrackballCamera fromPlusZ(VolumeSize s) {
    Camera c;
    c.target = glm::dvec3(s.x, s.y, s.z) * 0.5;
    c.eye = c.target + glm::dvec3(0.0, 0.0, 2.0 * s.x);
    return TrackballCamera(c);
}
} // namespace

TEST(Camera, CentrePixelRayPointsAtTargetFromNearPlane) {
    Camera c;
    c.eye = {0, 0, 10};
    c.target = {0, 0, 0};
    c.nearPlane = 0.5;
    // Odd image: the middle pixel's centre is exactly on the axis.
    const Ray r = c.pixelRay(50, 50, 101, 101);
    expectNear(r.direction, {0, 0, -1});
    expectNear(r.origin, {0, 0, 9.5});
}

TEST(Camera, PixelRaysAgreeWithProjectionMatrix) {
    Camera c;
    c.eye = {3, 4, 20};
    c.target = {1, 2, 0};
    c.up = {0, 1, 0};
    const int w = 64, h = 48;
    const glm::dmat4 vp = c.projection(double(w) / h) * c.view();
    for (auto [px, py] : {std::pair{0, 0}, {63, 47}, {10, 30}}) {
        const Ray r = c.pixelRay(px, py, w, h);
        const glm::dvec4 clip = vp * glm::dvec4(r.origin + 7.0 * r.direction, 1.0);
        const double ndcX = clip.x / clip.w, ndcY = clip.y / clip.w;
        EXPECT_NEAR(ndcX, 2.0 * (px + 0.5) / w - 1.0, 1e-9);
        EXPECT_NEAR(ndcY, 1.0 - 2.0 * (py + 0.5) / h, 1e-9); // row 0 = top
        // The origin lies on the near plane: NDC depth −1.
        const glm::dvec4 o = vp * glm::dvec4(r.origin, 1.0);
        EXPECT_NEAR(o.z / o.w, -1.0, 1e-9);
    }
}

TEST(Camera, ValidateRejectsDegenerateCameras) {
    Camera c;
    c.eye = c.target = {1, 1, 1};
    EXPECT_THROW(c.validate(), InputError);
    c = Camera{};
    c.up = {0, 0, 1}; // parallel to view direction (eye on +z looking at origin)
    EXPECT_THROW(c.validate(), InputError);
    c = Camera{};
    c.nearPlane = 0;
    EXPECT_THROW(c.validate(), InputError);
    c = Camera{};
    c.farPlane = c.nearPlane / 2;
    EXPECT_THROW(c.validate(), InputError);
    c = Camera{};
    c.fovYDeg = 180;
    EXPECT_THROW(c.validate(), InputError);
    EXPECT_NO_THROW(Camera{}.validate());
}

TEST(Trackball, ResetFramesTheVolume) {
    TrackballCamera t;
    t.rotate(40, 10);
    t.reset({40, 20, 10}, 2.0);
    const Camera c = t.camera(), want = Camera::framing(VolumeSize{40, 20, 10}, 2.0); // FramingTest.cpp
    expectNear(c.target, want.target, 1e-9);
    expectNear(c.eye, want.eye, 1e-9);
    expectNear(c.up, want.up, 1e-9);
}

TEST(Trackball, LeftDragRotatesHalfADegreePerPixel) {
    TrackballCamera t = fromPlusZ({10, 10, 10});
    t.rotate(180.0, 0.0); // 90° about up
    const Camera c = t.camera();
    const glm::dvec3 d = glm::normalize(c.eye - c.target);
    // rot(up, −90°) applied to +z gives −x.
    expectNear(d, {-1, 0, 0}, 1e-9);
    EXPECT_NEAR(glm::length(c.eye - c.target), 20.0, 1e-9);
}

TEST(Trackball, PanAndZoom) {
    TrackballCamera t = fromPlusZ({100, 100, 100}); // distance 200
    t.pan(10, 0, 200, 100);   // 0.1·10·200/200 = 1 unit along left (−x)
    expectNear(t.centre(), {49, 50, 50});
    t.pan(0, 5, 200, 100);    // 0.1·5·200/100 = 1 unit along up
    expectNear(t.centre(), {49, 51, 50});
    t.zoom(120); // one notch: −12
    EXPECT_NEAR(t.distance(), 188.0, 1e-12);
    t.zoom(1e6);
    EXPECT_EQ(t.distance(), TrackballCamera::kMinDistance);
}

TEST(Trackball, RoundTripsThroughLookAt) {
    TrackballCamera t = fromPlusZ({30, 20, 10});
    t.rotate(37, -12);
    t.pan(5, 9, 300, 200);
    const Camera c = t.camera();
    const Camera back = TrackballCamera(c).camera();
    expectNear(back.eye, c.eye, 1e-9);
    expectNear(back.target, c.target, 1e-9);
    expectNear(back.up, c.up, 1e-9);
}
