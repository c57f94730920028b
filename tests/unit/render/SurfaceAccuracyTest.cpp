// render/SurfaceAccuracy against analytic answers: a voxelised ball measured against its own sphere
// is close (under a voxel) and measured against a sphere one voxel larger is one voxel further
// off; a flat face is found exactly by both surface modes, with exact normals; and on a ball
// material-surfacenets' surface is closer and its normals truer than material-mc's.
#include "MaterialTestUtil.h"

#include "render/SurfaceAccuracy.h"

#include "core/Error.h"

#include <gtest/gtest.h>

namespace mvr {
namespace {

Scene ballScene(int n, double radius) {
    const VolumeSize vs{n, n, n};
    std::vector<std::uint8_t> l(std::size_t(n) * n * n);
    const glm::dvec3 c(n / 2.0);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                l[std::size_t(x + n * (y + n * z))] = glm::length(glm::dvec3(x, y, z) + 0.5 - c) < radius ? 1 : 0;
    Scene s = test::labelScene(vs, l, 1);
    s.tf.setTransition(0, 1, {1, 1, 1, 1});
    s.settings.shading = true;
    return s;
}

TEST(SurfaceAccuracy, MeasuresDistanceAndAngleToTheSphere) {
    const int n = 32;
    const double r = 11.3;
    Scene s = ballScene(n, r);
    const Camera cam = test::orbitCamera(n, 30, 20, 2.0);
    SurfaceAccuracy a[2];
    for (int i = 0; i < 2; ++i) {
        s.settings.mode = i == 0 ? RenderMode::MaterialMC : RenderMode::MaterialSurfaceNets;
        a[i] = sphereSurfaceAccuracy(s, cam, 48, 48, glm::dvec3(n / 2.0), r);
        SCOPED_TRACE(renderModeName(s.settings.mode));
        EXPECT_GT(a[i].rays, 300);
        EXPECT_GE(a[i].hits, a[i].rays * 95 / 100); // silhouette rays may slip between the voxels
        EXPECT_LT(a[i].meanDistance, 0.5);
        EXPECT_LT(a[i].meanAngleDeg, 20.0);
        // The same surface against a sphere one voxel smaller: about one voxel further.
        const SurfaceAccuracy off = sphereSurfaceAccuracy(s, cam, 48, 48, glm::dvec3(n / 2.0), r - 1.0);
        EXPECT_NEAR(off.meanDistance, 1.0, 0.5);
        EXPECT_GT(off.meanDistance, a[i].meanDistance + 0.5);
    }
    EXPECT_LT(a[1].meanDistance, a[0].meanDistance);
    EXPECT_LT(a[1].meanAngleDeg, a[0].meanAngleDeg);
}

TEST(SurfaceAccuracy, AFlatFaceIsExactForBothModes) {
    // A half-space x ≥ 8 seen along −x: both modes put it on x = 8 with normal +x; a sphere huge
    // enough to be that plane near the axis (centre far along +x).
    const int n = 16;
    const VolumeSize vs{n, n, n};
    std::vector<std::uint8_t> l(std::size_t(n) * n * n);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) l[std::size_t(x + n * (y + n * z))] = x >= 8 ? 1 : 0;
    Scene s = test::labelScene(vs, l, 1);
    s.settings.clipMin = {0.0, 0.25, 0.25};
    s.settings.clipMax = {1.0, 0.75, 0.75};
    Camera cam;
    cam.eye = {-30, 8, 8};
    cam.target = {8, 8, 8};
    cam.fovYDeg = 5;
    for (RenderMode m : {RenderMode::MaterialMC, RenderMode::MaterialSurfaceNets}) {
        s.settings.mode = m;
        const SurfaceAccuracy a = sphereSurfaceAccuracy(s, cam, 16, 16, {1e6 + 8.0, 8, 8}, 1e6);
        EXPECT_EQ(a.hits, 256) << renderModeName(m);
        EXPECT_LT(a.maxDistance, 2e-3) << renderModeName(m);
        EXPECT_LT(a.meanAngleDeg, 0.1) << renderModeName(m);
    }
    s.settings.mode = RenderMode::MaterialNN;
    EXPECT_THROW(sphereSurfaceAccuracy(s, cam, 16, 16, {0, 0, 0}, 1.0), InputError);
}

} // namespace
} // namespace mvr
