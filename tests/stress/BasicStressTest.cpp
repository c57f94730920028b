// Numerical stress of the basic-TF modes (issue "Headless GL renderer", item 9): axis-parallel rays,
// origins on faces, rays through edges and corners, cameras inside, step-size independence of the
// exact opacity correction, hundreds of random cameras without NaN/Inf, degenerate volumes.
#include "core/Error.h"
#include "core/Phantom.h"
#include "core/Random.h"
#include "render/HeadlessContext.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include "render/FloatImageCompare.h"
#include "render/GlTestContext.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>

using namespace mvr;

namespace {

Scene sceneOf(const Phantom& ph, RenderMode mode) {
    Scene s;
    s.volume = std::make_shared<Volume>(ph.volume);
    s.embedding = std::make_shared<Embedding>(ph.embedding);
    s.tf = ph.tf;
    s.settings.mode = mode;
    return s;
}

Phantom phantom(int n, int d = 4) {
    PhantomParams p;
    p.size = n;
    p.dims = d;
    p.seed = 3;
    return makePhantom(p);
}

bool allFinite(const std::vector<float>& img) {
    for (float v : img)
        if (!std::isfinite(v)) return false;
    return true;
}

using test::compareFloat;
using test::meanAbsDiff;

const RenderMode kBasic[] = {RenderMode::NN, RenderMode::Preclass, RenderMode::Embedded, RenderMode::MIP};

class BasicStress : public ::testing::TestWithParam<GlBackend> {
protected:
    void SetUp() override {
        ctx = HeadlessContext::create(GetParam());
        renderer = std::make_unique<Renderer>(ctx->limits());
    }
    std::vector<float> render(const Scene& s, const Camera& c, int w = 48, int h = 48) {
        renderer->render(s, c, w, h);
        return renderer->readFloat();
    }
    std::unique_ptr<HeadlessContext> ctx;
    std::unique_ptr<Renderer> renderer;
};

TEST_P(BasicStress, SpecialRaysMatchTheOracleAndStayFinite) {
    const Phantom ph = phantom(16);
    struct Cam {
        glm::dvec3 eye, target, up;
        int axis; // the axis the central ray runs along, −1 if oblique
    };
    const Cam cams[] = {
        {{8, 8, 40}, {8, 8, 0}, {0, 1, 0}, 2},     // axis-parallel rays along −z
        {{8, 8, 16}, {8, 8, 0}, {0, 1, 0}, 2},     // eye exactly on the +z face
        {{40, 40, 40}, {0, 0, 0}, {0, 1, 0}, -1},  // the central ray runs through two corners
        {{8, 16, 40}, {8, 16, 0}, {0, 1, 0}, 2},   // rays along the top face / edges (y = H)
        {{8, 8, 8}, {16, 8, 8}, {0, 1, 0}, 0},     // camera inside, axis-parallel
        {{0, 0, 0}, {16, 16, 16}, {0, 1, 0}, -1},  // camera on a corner
    };
    // Odd, so the centre pixel's ray is the optical axis itself: exactly axis-parallel for the
    // axis cameras (the ray setup's parallel-ray branch, |dir_i| < 1e-7), and exactly through the
    // corners for the diagonal ones. With an even size no pixel centre lies on the axis.
    constexpr int n = 49, c0 = n / 2;
    auto cameraOf = [](const Cam& c) {
        Camera cam;
        cam.eye = c.eye;
        cam.target = c.target;
        cam.up = c.up;
        return cam;
    };
    for (const Cam& c : cams) {
        if (c.axis < 0) continue;
        const FloatRay ray = shaderRay(cameraOf(c), glm::dvec3(0), glm::dvec3(16), 0.5f, c0, c0, n, n);
        for (int i = 0; i < 3; ++i)
            if (i != c.axis) {
                EXPECT_LT(std::abs(ray.dir[i]), 1e-7f) << "centre ray not axis-parallel, eye " << c.eye.x << ","
                                                       << c.eye.y << "," << c.eye.z << " component " << i;
            }
        EXPECT_GT(ray.samples, 0) << "centre ray misses the volume, eye " << c.eye.x << "," << c.eye.y << ","
                                  << c.eye.z;
    }
    for (RenderMode m : kBasic) {
        Scene s = sceneOf(ph, m);
        const ReferenceRenderer oracle(s);
        for (const Cam& c : cams) {
            const Camera cam = cameraOf(c);
            const auto gl = render(s, cam, n, n);
            const auto ref = oracle.render(cam, n, n);
            ASSERT_TRUE(allFinite(gl)) << renderModeName(m);
            std::ostringstream what;
            what << renderModeName(m) << " eye " << c.eye.x << "," << c.eye.y << "," << c.eye.z;
            const test::FloatDiff all = compareFloat(gl, ref, n, n, 2.0 / 255);
            ASSERT_FALSE(all.sizeMismatch) << what.str() << ": " << all.worst;
            EXPECT_LE(all.fractionOver, 0.002) << what.str() << ": " << all.worst;
            // The special rays themselves — the centre row and column, through the axis — all
            // within 2/255, not just most of the image.
            const test::FloatDiff axis =
                compareFloat(gl, ref, n, n, 2.0 / 255, [](int x, int y) { return x == c0 || y == c0; });
            EXPECT_LE(axis.maxDiff, 2.0 / 255) << what.str() << " centre row/column: " << axis.worst;
        }
    }
}

TEST_P(BasicStress, ExactOpacityCorrectionIsStepSizeIndependent) {
    // docs/decisions.md D1 analytically: a homogeneous volume of one colour with alpha a per voxel must show
    // alpha 1 − (1 − a)^L for a chord of length L, at every step size (the reference's linear
    // a·Δ gives 1 − (1 − aΔ)^(L/Δ), which depends on Δ: 0.33 vs 0.30 for L = 4, a = 0.1).
    const VolumeSize size{12, 12, 12};
    const std::int64_t n = size.voxels();
    Scene s;
    s.volume = std::make_shared<Volume>(size, 1, std::vector<float>(std::size_t(n), 1.f));
    std::vector<float> xy(std::size_t(2 * n));
    for (std::int64_t i = 0; i < n; ++i) xy[std::size_t(2 * i)] = float(i % 3), xy[std::size_t(2 * i + 1)] = float(i % 5);
    s.embedding = std::make_shared<Embedding>(xy);
    TfRegion r;
    r.rectMin = {-1, -1};
    r.rectMax = {2, 2};
    const float a = 0.1f;
    r.color = {0.2f, 0.6f, 1.0f, a};
    s.tf.addRegion(r);
    s.settings.ertThreshold = 1.0;
    s.settings.background = glm::dvec4(0.0); // so the pixel alpha is the accumulated alpha
    Camera cam;
    cam.target = glm::dvec3(6);
    cam.eye = cam.target + glm::dvec3(9, 7, 20);
    const int w = 40, h = 40;
    for (RenderMode m : {RenderMode::NN, RenderMode::Preclass, RenderMode::Embedded}) {
        s.settings.mode = m;
        for (double step : {0.25, 0.5, 1.0}) {
            s.settings.stepSize = step;
            const auto img = render(s, cam, w, h);
            std::size_t bad = 0, hit = 0;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const FloatRay ray = shaderRay(cam, glm::dvec3(0), glm::dvec3(12), float(step), x, y, w, h);
                    const double L = ray.samples ? double(ray.tExit) - double(ray.tEnter) : 0.0;
                    const double expected = 1.0 - std::pow(1.0 - a, L);
                    hit += ray.samples > 0;
                    bad += std::abs(img[4 * std::size_t(y * w + x) + 3] - expected) > 2.0 / 255;
                }
            EXPECT_GT(hit, std::size_t(w * h / 4));
            EXPECT_EQ(bad, 0u) << renderModeName(m) << " step " << step;
        }
    }
}

TEST_P(BasicStress, PhantomImagesAgreeAcrossStepSizes) {
    const Phantom ph = phantom(32);
    Camera cam;
    cam.target = glm::dvec3(16);
    cam.eye = cam.target + glm::dvec3(20, 14, 36);
    for (RenderMode m : {RenderMode::Preclass, RenderMode::Embedded}) {
        Scene s = sceneOf(ph, m);
        s.settings.stepSize = 0.25;
        const auto fine = render(s, cam, 64, 64);
        for (double step : {0.5, 1.0}) {
            s.settings.stepSize = step;
            const auto coarse = render(s, cam, 64, 64);
            // Thin shells sampled at Δ = 1 alias in `embedded` (interpolated positions sweep
            // through other regions between clusters); the mean still agrees closely.
            EXPECT_LT(meanAbsDiff(fine, coarse), 3.0 / 255) << renderModeName(m) << " step " << step;
        }
    }
}

TEST_P(BasicStress, RandomCamerasNeverProduceNaNOrInf) {
    const Phantom ph = phantom(16);
    Random rng(2024);
    for (RenderMode m : kBasic) {
        Scene s = sceneOf(ph, m);
        for (int i = 0; i < 75; ++i) { // 4 modes × 75 = 300 cameras
            Camera cam;
            cam.eye = {rng.uniform(-20, 36), rng.uniform(-20, 36), rng.uniform(-20, 36)};
            cam.target = {rng.uniform(0, 16), rng.uniform(0, 16), rng.uniform(0, 16)};
            if (glm::length(cam.target - cam.eye) < 1e-3) continue;
            const glm::dvec3 f = glm::normalize(cam.target - cam.eye);
            cam.up = std::abs(f.y) > 0.99 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            cam.fovYDeg = rng.uniform(10, 120);
            s.settings.stepSize = rng.uniform(0.05, 3.0);
            ASSERT_TRUE(allFinite(render(s, cam, 24, 24))) << renderModeName(m) << " camera " << i;
        }
    }
}

TEST_P(BasicStress, DegenerateVolumesRenderOrFailClearly) {
    struct Shape {
        VolumeSize size;
        int dims;
    };
    for (const Shape& sh : {Shape{{1, 1, 1}, 1}, Shape{{1, 8, 8}, 3}, Shape{{8, 8, 1}, 2}, Shape{{4, 4, 4}, 550}}) {
        const std::int64_t n = sh.size.voxels();
        std::vector<float> values(std::size_t(n * sh.dims));
        std::vector<float> xy(std::size_t(2 * n));
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = float(i % 7) / 7.f;
        for (std::size_t i = 0; i < xy.size(); ++i) xy[i] = float((i * 37) % 11);
        Scene s;
        s.volume = std::make_shared<Volume>(sh.size, sh.dims, values);
        s.embedding = std::make_shared<Embedding>(xy);
        TfRegion r;
        r.rectMin = {0, 0};
        r.rectMax = {1, 1};
        r.color = {1, 0.5f, 0.2f, 0.5f};
        s.tf.addRegion(r);
        Camera cam = Camera::framing(sh.size);
        cam.eye += glm::dvec3(3, 2, 0);
        for (RenderMode m : kBasic) {
            s.settings.mode = m;
            const auto img = render(s, cam, 16, 16);
            EXPECT_TRUE(allFinite(img));
            double sum = 0;
            for (std::size_t i = 0; i < img.size(); i += 4) sum += img[i];
            if (m != RenderMode::MIP || sh.size.voxels() > 1) {
                EXPECT_GT(sum, 0.0) << renderModeName(m);
            }
        }
    }
    // Impossible parameters are errors, not crashes.
    const Phantom ph = phantom(8);
    Scene s = sceneOf(ph, RenderMode::MIP);
    s.settings.mipDimension = 99;
    EXPECT_THROW(render(s, Camera::framing(ph.volume.size())), InputError);
    s.settings.mipDimension = 0;
    EXPECT_THROW(renderer->render(s, Camera::framing(ph.volume.size()), 0, 10), InputError);
}

INSTANTIATE_TEST_SUITE_P(Backends, BasicStress, ::testing::ValuesIn(test::testBackends()),
                         [](const auto& p) { return std::string(glBackendName(p.param)); });

} // namespace
