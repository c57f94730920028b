#include "render/ReferenceRenderer.h"

#include "render/LinearSample.h"

#include "core/Error.h"
#include "core/Color.h"
#include "core/RayGeometry.h"
#include "core/derived/VoxelTables.h"
#include "render/MaterialReference.h"

#include <algorithm>
#include <cmath>

namespace mvr {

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

ReferenceRenderer::ReferenceRenderer(const Scene& scene) : scene_(scene), mode_(scene.settings.mode) {
    if (!scene.volume || !scene.embedding) throw InputError("<scene>", "volume/embedding", "loaded scene data");
    const Volume& v = *scene.volume;
    size_ = {v.width(), v.height(), v.depth()};
    const ClipBox box = clipBoxVoxels(glm::dvec3(size_), scene.settings.clipMin, scene.settings.clipMax);
    clipLo_ = glm::vec3(box.lo); // the shaders' uniforms
    clipHi_ = glm::vec3(box.hi);
    if (isTwoStepMaterialMode(mode_)) {
        material_ = std::make_shared<const MaterialReference>(scene);
        return;
    }
    switch (mode_) {
    case RenderMode::NN:
    case RenderMode::Preclass:
        tf_ = rasterizeColorTf(scene.tf);
        colors_ = premultipliedColorVolume(v, *scene.embedding, tf_);
        break;
    case RenderMode::Embedded:
        tf_ = rasterizeColorTf(scene.tf);
        embedding_ = embeddingVolume(v, *scene.embedding);
        break;
    case RenderMode::MIP:
        channel_ = channelVolume(v, scene.settings.mipDimension);
        channelMin_ = v.unmaskedRange(scene.settings.mipDimension).min;
        channelMax_ = v.unmaskedRange(scene.settings.mipDimension).max;
        break;
    default:
        throw InputError("<scene>", "settings.mode", "a mode the oracle implements (nn, preclass, embedded, mip)",
                         std::string(renderModeName(mode_)));
    }
}

template <int C>
glm::dvec4 ReferenceRenderer::trilinear(const std::vector<float>& data, const glm::dvec3& p) const {
    return sampleLinear3D<C>(data.data(), size_, p);
}

glm::dvec4 ReferenceRenderer::sampleColor(const glm::dvec3& p) const {
    switch (mode_) {
    case RenderMode::NN: {
        const glm::ivec3 v = voxelInClip(glm::vec3(p), clipLo_, clipHi_, size_);
        const float* c = colors_.data() + 4 * (v.x + std::int64_t(size_.x) * (v.y + std::int64_t(size_.y) * v.z));
        if (c[3] <= 0.f) return glm::dvec4(0.0);
        return {double(c[0]) / c[3], double(c[1]) / c[3], double(c[2]) / c[3], c[3]};
    }
    case RenderMode::Preclass: {
        const glm::dvec4 c = trilinear<4>(colors_, p);
        if (c.a <= 0.0) return glm::dvec4(0.0);
        return {c.r / c.a, c.g / c.a, c.b / c.a, c.a};
    }
    case RenderMode::Embedded: {
        const glm::dvec4 e = trilinear<4>(embedding_, p);
        if (e.z < 0.5) return glm::dvec4(0.0);
        return sampleColorTfBilinear(tf_, e.x / e.z, e.y / e.z);
    }
    default: return glm::dvec4(0.0);
    }
}

glm::dvec4 ReferenceRenderer::accumulate(const Camera& camera, int px, int py, int width, int height) const {
    if (material_) return material_->accumulate(camera, px, py, width, height);
    const RenderSettings& s = scene_.settings;
    const float step = float(s.stepSize);
    // shaderRay rounds the box to float as the uniforms do: the constructor's clipLo_ / clipHi_.
    const FloatRay r = shaderRay(camera, glm::dvec3(clipLo_), glm::dvec3(clipHi_), step, px, py, width, height);
    glm::dvec4 acc(0.0);
    if (mode_ == RenderMode::MIP) {
        double m = channelMin_;
        bool hit = false;
        for (int i = 0; i < r.samples; ++i) {
            const glm::vec3 p = r.origin + (r.tEnter + float(i) * step) * r.dir;
            const glm::dvec4 xo = trilinear<2>(channel_, glm::dvec3(p)); // (x·o, o)
            if (xo.y < 0.5) continue;                                     // air
            hit = true;
            m = std::max(m, xo.x / xo.y);
        }
        if (hit) {
            const double g = std::clamp((m - channelMin_) / std::max(channelMax_ - channelMin_, 1e-30), 0.0, 1.0);
            acc = glm::dvec4(g, g, g, 1.0);
        }
    } else {
        for (int i = 0; i < r.samples; ++i) {
            const float t = r.tEnter + float(i) * step;
            const glm::vec3 p = r.origin + t * r.dir;
            const glm::dvec4 c = sampleColor(glm::dvec3(p));
            if (c.a <= 0.0) continue;
            const double len = std::min(double(step), double(r.tExit) - double(t));
            const double a = c.a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(c.a, 0.0, 1.0), len);
            const double w = (1.0 - acc.a) * a;
            acc += glm::dvec4(w * glm::dvec3(c), w);
            if (acc.a >= s.ertThreshold) break;
        }
    }
    return acc;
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
