// GL vs CPU oracle (DESIGN idea 4): each basic mode within 2/255 on ≥ 99.9 % of the pixels for
// cameras outside, inside, axis-aligned and grazing, several step sizes and clip boxes, on both
// headless backends.
#include "core/Phantom.h"
#include "render/HeadlessContext.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"

#include <gtest/gtest.h>

#include <cmath>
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

struct Comparison {
    double fractionOver = 0, maxDiff = 0;
    std::string worst;
};

Comparison compare(const std::vector<float>& a, const std::vector<float>& b, int w, double threshold) {
    Comparison c;
    std::size_t over = 0;
    const std::size_t pixels = a.size() / 4;
    for (std::size_t i = 0; i < pixels; ++i) {
        double d = 0;
        for (int k = 0; k < 4; ++k) d = std::max(d, double(std::abs(a[4 * i + k] - b[4 * i + k])));
        if (!std::isfinite(a[4 * i]) || !std::isfinite(a[4 * i + 3])) d = 1e9;
        if (d > threshold) ++over;
        if (d > c.maxDiff) {
            c.maxDiff = d;
            std::ostringstream s;
            s << "pixel (" << i % std::size_t(w) << "," << i / std::size_t(w) << ") gl " << a[4 * i] << " " << a[4 * i + 1]
              << " " << a[4 * i + 2] << " " << a[4 * i + 3] << " oracle " << b[4 * i] << " " << b[4 * i + 1] << " "
              << b[4 * i + 2] << " " << b[4 * i + 3];
            c.worst = s.str();
        }
    }
    c.fractionOver = double(over) / double(pixels);
    return c;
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
    const Comparison c = compare(gl, cpu, w, 2.0 / 255.0);
    EXPECT_LE(c.fractionOver, 0.001) << "max diff " << c.maxDiff * 255 << "/255 at " << c.worst;
    // Something must have been drawn, or the comparison would be vacuous.
    double sum = 0;
    for (std::size_t i = 0; i < gl.size(); i += 4) sum += gl[i] + gl[i + 1] + gl[i + 2];
    EXPECT_GT(sum, 1.0);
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
                         ::testing::Combine(::testing::Values(GlBackend::OsMesa, GlBackend::Egl),
                                            ::testing::ValuesIn(kCases)),
                         [](const auto& p) {
                             return std::string(glBackendName(std::get<0>(p.param))) + "_" +
                                    std::get<1>(p.param).name;
                         });

} // namespace
