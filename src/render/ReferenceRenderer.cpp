#include "render/ReferenceRenderer.h"

#include "core/Color.h"
#include "core/Error.h"
#include "core/RayGeometry.h"
#include "render/ModePass.h"

#include <algorithm>
#include <cmath>

namespace mvr {

FloatBox shaderClipBox(const Scene& scene) {
    const Volume& v = *scene.volume;
    const ClipBox box = clipBoxVoxels(glm::dvec3(v.width(), v.height(), v.depth()), scene.settings.clipMin,
                                      scene.settings.clipMax);
    return {glm::vec3(box.lo), glm::vec3(box.hi)};
}

FloatRay shaderRay(const Camera& c, const glm::dvec3& boxLo, const glm::dvec3& boxHi, float step, int px, int py,
                   int width, int height) {
    // Same uniforms as Renderer::setCommonUniforms, same expressions as ray_setup.glsl.
    const glm::dvec3 fd = glm::normalize(c.target - c.eye);
    const glm::dvec3 rd = glm::normalize(glm::cross(fd, c.up));
    const glm::dvec3 ud = glm::cross(rd, fd);
    const double tanHalf = std::tan(glm::radians(c.fovYDeg) * 0.5);
    const double aspect = double(width) / double(height);
    const glm::vec3 eye(c.eye), f(fd), r(rd * (tanHalf * aspect)), u(ud * tanHalf);
    const glm::vec3 lo(boxLo), hi(boxHi);
    const float fx = float(px) + 0.5f;
    const float fy = float(height - 1 - py) + 0.5f;
    const glm::vec2 ndc(2.f * fx / float(width) - 1.f, 2.f * fy / float(height) - 1.f);
    const glm::vec3 dirCam = f + r * ndc.x + u * ndc.y;
    FloatRay ray;
    ray.origin = eye + dirCam * float(c.nearPlane);
    ray.dir = glm::normalize(dirCam);
    float t0 = 0.f, t1 = 3.0e38f;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(ray.dir[i]) < 1e-7f) {
            if (ray.origin[i] < lo[i] || ray.origin[i] > hi[i]) return ray;
            continue;
        }
        const float inv = 1.f / ray.dir[i];
        const float a = (lo[i] - ray.origin[i]) * inv, b = (hi[i] - ray.origin[i]) * inv;
        t0 = std::max(t0, std::min(a, b));
        t1 = std::min(t1, std::max(a, b));
    }
    if (!(t1 - t0 > 1e-6f)) return ray;
    ray.tEnter = t0;
    ray.tExit = t1;
    ray.samples = std::max(1, int(std::ceil((t1 - t0) / step)));
    return ray;
}

ReferenceRenderer::ReferenceRenderer(const Scene& scene) : scene_(scene) {
    if (!scene.volume || !scene.embedding) throw InputError("<scene>", "volume/embedding", "loaded scene data");
    const ModePass* pass = modePass(scene.settings.mode);
    if (!pass)
        throw InputError("<scene>", "settings.mode", "a mode with a fragment pass and an oracle (not full-data)",
                         std::string(renderModeName(scene.settings.mode)));
    oracle_ = pass->oracle(scene);
}

ReferenceRenderer::~ReferenceRenderer() = default;

glm::dvec4 ReferenceRenderer::accumulate(const Camera& camera, int px, int py, int width, int height) const {
    return oracle_->accumulate(camera, px, py, width, height);
}

glm::dvec4 ReferenceRenderer::pixel(const Camera& camera, int px, int py, int width, int height) const {
    const glm::dvec4 acc = accumulate(camera, px, py, width, height);
    return overBackground(acc, scene_.settings.background);
}

std::vector<float> ReferenceRenderer::render(const Camera& camera, int width, int height) const {
    std::vector<float> out(std::size_t(width) * std::size_t(height) * 4);
#pragma omp parallel for schedule(dynamic, 4)
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::dvec4 c = pixel(camera, x, y, width, height);
            float* o = out.data() + 4 * (std::size_t(y) * std::size_t(width) + std::size_t(x));
            o[0] = float(c.r);
            o[1] = float(c.g);
            o[2] = float(c.b);
            o[3] = float(c.a);
        }
    return out;
}

} // namespace mvr
