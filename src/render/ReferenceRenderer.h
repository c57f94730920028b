#pragma once
// The CPU oracle (DESIGN idea 4): a plain implementation of each mode's per-ray algorithm at the
// same sample positions as the GLSL. The ray set-up is evaluated in float with the shader's
// expressions (so both walk the same lattice); everything after it — interpolation, TF lookup,
// opacity correction, compositing — is double precision. No empty-space skipping: comparing with
// the GPU image proves that skipping never changes a pixel.
#include "core/Camera.h"
#include "core/Scene.h"
#include "core/TfTextures.h"

#include <glm/vec4.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace mvr {

struct FloatRay {
    glm::vec3 origin{0.f}, dir{0.f};
    float tEnter = 0.f, tExit = 0.f;
    int samples = 0; // 0 = miss
};

// The shader's setupRay(), in float.
FloatRay shaderRay(const Camera& c, const glm::dvec3& boxLo, const glm::dvec3& boxHi, float step, int px, int py,
                   int width, int height);

class MaterialReference; // the two-step material modes (MaterialReference.h)

class ReferenceRenderer {
public:
    explicit ReferenceRenderer(const Scene& scene);

    // Straight RGBA per pixel after the background, row 0 = top (like Renderer::readFloat()).
    std::vector<float> render(const Camera& camera, int width, int height) const;
    glm::dvec4 pixel(const Camera& camera, int px, int py, int width, int height) const;
    // The pixel's accumulated colour before the background.
    glm::dvec4 accumulate(const Camera& camera, int px, int py, int width, int height) const;

private:
    glm::dvec4 sampleColor(const glm::dvec3& p) const; // straight RGBA of one sample
    // GL_LINEAR + CLAMP_TO_EDGE over C floats per voxel (texel centres at i + ½).
    template <int C>
    glm::dvec4 trilinear(const std::vector<float>& data, const glm::dvec3& p) const;

    const Scene& scene_;
    RenderMode mode_;
    glm::ivec3 size_;
    glm::vec3 clipLo_{0.f}, clipHi_{0.f}; // the clip box in voxels, as the shaders get it (float)
    ColorTfImage tf_;
    std::vector<float> colors_;    // premultiplied per voxel
    std::vector<float> embedding_; // (u·o, v·o, o, 0)
    std::vector<float> channel_;
    double channelMin_ = 0, channelMax_ = 0;
    std::shared_ptr<const MaterialReference> material_; // set for material-nn/-embedded/-mc
};

} // namespace mvr
