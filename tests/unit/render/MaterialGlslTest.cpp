// The GLSL surface search and normal estimate of the material modes (common/material_surface.glsl)
// evaluated directly on the GPU against an analytic material (a tilted plane), next to the CPU
// oracle's functions: for rays along ±y, ±(1,1,0)/√2, in the xy-plane and along ±z — the rays
// that gave the reference parallel or NaN probe directions (docs/decisions.md D13) — the normal is finite,
// faces the viewer, matches the oracle and the plane; a search without a surface reports failure
// (no sentinel position).
#include "GlTestContext.h"

#include "render/MaterialReference.h"
#include "render/ShaderLibrary.h"
#include "render/gl/Framebuffer.h"
#include "render/gl/Program.h"
#include "render/gl/Texture.h"
#include "render/gl/VertexArray.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace mvr {
namespace {

using test::GlContextTest;

const std::vector<glm::dvec3> kDirs = {{0, 1, 0},   {0, -1, 0}, {1, 1, 0},    {-1, -1, 0}, {0.6, 0.8, 0},
                                       {-0.8, 0.6, 0}, {0, 0, 1}, {0, 0, -1}, {1, 0, 0},    {0.3, -0.5, 0.8}};

// The plane a ray along d meets: through c, normal tilted away from −d.
glm::dvec3 planeNormal(const glm::dvec3& d) {
    glm::dvec3 e1, e2;
    material::orthonormalBasis(d, e1, e2);
    return glm::normalize(-d + 0.35 * e1 - 0.2 * e2);
}

const glm::dvec3 kCentre(5.3, 5.1, 4.9);

std::string shaderSource(const std::vector<glm::dvec3>& dirs) {
    std::string dirList;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
        const glm::dvec3 d = glm::normalize(dirs[i]);
        const glm::dvec3 n = planeNormal(d);
        char buf[200];
        std::snprintf(buf, sizeof buf, "%svec3(%.9g, %.9g, %.9g), vec3(%.9g, %.9g, %.9g)", i ? ",\n    " : "", d.x, d.y,
                      d.z, n.x, n.y, n.z);
        dirList += buf;
    }
    char centre[100];
    std::snprintf(centre, sizeof centre, "vec3(%.9g, %.9g, %.9g)", kCentre.x, kCentre.y, kCentre.z);
    return std::string("#include \"common/ray_setup.glsl\"\n#include \"common/two_step.glsl\"\n") +
           "const int kCount = " + std::to_string(dirs.size()) + ";\n" +
           "const vec3 kRays[2 * kCount] = vec3[2 * kCount](\n    " + dirList + ");\n" +
           "const vec3 kCentre = " + centre + ";\n" + R"(
uniform bool uHomogeneous;
vec3 gPlaneN;
int materialAt(vec3 p) { return (!uHomogeneous && dot(p - kCentre, gPlaneN) < 0.0) ? 1 : 0; }
int nnMaterial(vec3 p) { return materialAt(floor(p) + 0.5); }
#include "common/material_surface.glsl"
out vec4 fragColor;
void main() {
    int i = int(gl_FragCoord.x);
    int row = int(gl_FragCoord.y);
    vec3 d = kRays[2 * i];
    gPlaneN = kRays[2 * i + 1];
    vec3 start = kCentre - 0.8 * d;
    vec3 pos;
    if (row == 0) {
        bool found = findSurface(start, 0.5 * d, 10, 0.5, pos);
        fragColor = vec4(found ? pos : vec3(-7.0), found ? 1.0 : 0.0);
    } else {
        vec3 surf, n;
        bool ok = findSurface(start, 0.5 * d, 10, 0.5, surf) && estimateNormal(surf, d, 0.5, 1, 0, 0, 1, 1, n);
        fragColor = vec4(ok ? n : vec3(-7.0), ok ? 1.0 : 0.0);
    }
}
)";
}

std::vector<float> runOnGpu(const std::vector<glm::dvec3>& dirs, bool homogeneous) {
    std::map<std::string, std::string, std::less<>> files;
    for (const EmbeddedShader& e : embeddedShaders()) files.emplace(std::string(e.path), std::string(e.source));
    files["test/material_surface_probe.frag"] = shaderSource(dirs);
    const ShaderLibrary lib(std::move(files));
    gl::Program p = gl::Program::graphics("test/material_surface_probe",
                                          lib.stage(GL_VERTEX_SHADER, "common/fullscreen.vert"),
                                          lib.stage(GL_FRAGMENT_SHADER, "test/material_surface_probe.frag"));
    const int w = int(dirs.size()), h = 2;
    gl::Texture target = gl::Texture::create2D(GL_RGBA32F, w, h);
    gl::Framebuffer fb;
    fb.attachColor(0, target);
    fb.checkComplete("probe target");
    fb.bind();
    glViewport(0, 0, w, h);
    p.setUniform("uHomogeneous", homogeneous);
    p.setUniform("uClutterRemoval", false);
    p.use();
    gl::VertexArray vao;
    vao.drawFullScreenTriangle();
    std::vector<float> out = fb.readPixelsRgba32f(0, 0, 0, w, h); // row 0 = gl_FragCoord.y 0.5
    gl::Framebuffer::bindDefault();
    return out;
}

using MaterialGlslTest = GlContextTest;

TEST_P(MaterialGlslTest, SurfaceSearchAndNormalsOnDegenerateRays) {
    const std::vector<float> gpu = runOnGpu(kDirs, false);
    const int w = int(kDirs.size());
    for (int i = 0; i < w; ++i) {
        const glm::dvec3 d = glm::normalize(kDirs[std::size_t(i)]);
        const glm::dvec3 np = planeNormal(d);
        SCOPED_TRACE("ray " + std::to_string(d.x) + " " + std::to_string(d.y) + " " + std::to_string(d.z));
        const material::MaterialFn mat = [&](const glm::dvec3& p) { return glm::dot(p - kCentre, np) < 0.0 ? 1 : 0; };
        const material::MaterialFn nn = [&](const glm::dvec3& p) { return mat(glm::floor(p) + 0.5); };
        const glm::dvec3 start = kCentre - 0.8 * d;
        const auto surf = material::findSurface(mat, start, 0.5 * d, 10, 0.5);
        ASSERT_TRUE(surf.has_value());
        const float* s = gpu.data() + 4 * i;
        ASSERT_EQ(s[3], 1.f) << "GPU search found the plane";
        EXPECT_NEAR(glm::dot(glm::dvec3(s[0], s[1], s[2]) - kCentre, np), 0.0, 2e-3);
        EXPECT_NEAR(glm::distance(glm::dvec3(s[0], s[1], s[2]), *surf), 0.0, 1e-4);

        const auto n = material::estimateNormal(mat, nn, false, *surf, d, 0.5, 1, 0, 0, 1, 1);
        ASSERT_TRUE(n.has_value());
        const float* g = gpu.data() + 4 * (w + i);
        ASSERT_EQ(g[3], 1.f) << "GPU normal estimate succeeded";
        const glm::dvec3 gn(g[0], g[1], g[2]);
        ASSERT_TRUE(std::isfinite(gn.x) && std::isfinite(gn.y) && std::isfinite(gn.z));
        EXPECT_NEAR(glm::length(gn), 1.0, 1e-5);
        EXPECT_LT(glm::dot(gn, d), 0.0) << "faces the viewer";
        EXPECT_GT(glm::dot(gn, np), 0.99) << "close to the plane normal (which faces the viewer)";
        EXPECT_NEAR(glm::distance(gn, *n), 0.0, 1e-3) << "GPU and oracle agree";
    }
}

TEST_P(MaterialGlslTest, SearchWithoutSurfaceReportsFailure) {
    const std::vector<float> gpu = runOnGpu(kDirs, true);
    const int w = int(kDirs.size());
    for (int i = 0; i < w; ++i) {
        EXPECT_EQ(gpu[std::size_t(4 * i + 3)], 0.f) << "ray " << i << ": no surface, no position";
        EXPECT_EQ(gpu[std::size_t(4 * (w + i) + 3)], 0.f) << "ray " << i << ": no surface, no normal";
    }
}

MVR_INSTANTIATE_FOR_BACKENDS(MaterialGlslTest);

} // namespace
} // namespace mvr
