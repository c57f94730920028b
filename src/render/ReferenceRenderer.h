#pragma once
// The CPU oracle (docs/architecture.md, "Mode passes"): a plain implementation of each mode's
// per-ray algorithm at the same sample positions as the GLSL. The ray set-up is evaluated in float
// with the shader's expressions (so both walk the same lattice); everything after it —
// interpolation, TF lookup, opacity correction, compositing — is double precision. No empty-space
// skipping: comparing with the GPU image proves that skipping never changes a pixel.
#include "core/Camera.h"
#include "core/Scene.h"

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

// The clip box in voxels as the shaders get it (uBoxLo / uBoxHi: rounded to float).
struct FloatBox {
    glm::vec3 lo{0.f}, hi{0.f};
};
FloatBox shaderClipBox(const Scene& scene);

// The shader's setupRay(), in float.
FloatRay shaderRay(const Camera& c, const glm::dvec3& boxLo, const glm::dvec3& boxHi, float step, int px, int py,
                   int width, int height);

class ModeOracle; // the mode's oracle (ModePass.h)

// Renders a scene with its mode's oracle (ModePass::oracle) and the background, pixel by pixel.
class ReferenceRenderer {
public:
    // Throws InputError for a scene without data or a mode that has no oracle (full-data modes).
    explicit ReferenceRenderer(const Scene& scene);
    ~ReferenceRenderer();

    // Straight RGBA per pixel after the background, row 0 = top (like Renderer::readFloat()).
    std::vector<float> render(const Camera& camera, int width, int height) const;
    glm::dvec4 pixel(const Camera& camera, int px, int py, int width, int height) const;
    // The pixel's accumulated colour before the background.
    glm::dvec4 accumulate(const Camera& camera, int px, int py, int width, int height) const;

private:
    const Scene& scene_;
    std::unique_ptr<ModeOracle> oracle_;
};

} // namespace mvr
