#pragma once
// One pass object per fragment-shader mode (the basic, two-step and MIP families): which shader
// draws it, which derived tables it updates and binds, and its CPU oracle. The renderer and the
// oracle dispatch through these instead of switching on the mode; the full-data family has its
// own pipeline (FullDataRenderer). src/render/README.md says how to add a mode.
#include "core/Camera.h"
#include "core/RenderMode.h"
#include "core/Scene.h"
#include "render/DerivedTables.h"
#include "render/gl/Program.h"

#include <glm/vec4.hpp>

#include <functional>
#include <memory>
#include <string>

namespace mvr {

class ShaderLibrary;

// Texture units by name: each sampler a pass binds gets the next free unit, and the unit is
// set on the sampler uniform in the same call (no hand-paired numbers).
class TextureBinder {
public:
    explicit TextureBinder(const gl::Program& p) : program_(p) {}
    void bind(std::string_view sampler, const gl::Texture& t);
    const gl::Program& program() const { return program_; }
    int used() const { return next_; }

private:
    const gl::Program& program_;
    int next_ = 0;
};

// A mode's CPU reference for one scene: the straight RGBA a pixel's ray accumulates, before the
// background (the oracle of the GLSL pass; ReferenceRenderer adds the background).
class ModeOracle {
public:
    virtual ~ModeOracle() = default;
    virtual glm::dvec4 accumulate(const Camera& camera, int px, int py, int width, int height) const = 0;
};

// The basic family's oracle: the fixed-step front-to-back march of common/raymarch.glsl over a
// per-sample straight-RGBA function at voxel-space position p (the mode's `sampleColor`).
using SampleColorFn = std::function<glm::dvec4(const glm::dvec3& p)>;
std::unique_ptr<ModeOracle> makeRaymarchOracle(const Scene& scene, SampleColorFn sample);

class ModePass {
public:
    virtual ~ModePass() = default;
    // The fragment shader (a path of `shaders()`); it may depend on the settings.
    virtual std::string fragment(const RenderSettings& s) const = 0;
    // Where the fragment is found (default: the shaders compiled into the binary).
    virtual const ShaderLibrary& shaders() const;
    // Updates the tables the pass needs and binds them (with its mode-specific uniforms); returns
    // the occupancy table empty-space skipping uses, or nullptr when the mode has none.
    virtual const OccupancyTable* bind(DerivedTables& tables, const Scene& scene, TextureBinder& b) const = 0;
    virtual std::unique_ptr<ModeOracle> oracle(const Scene& scene) const = 0;
};

// The pass of a fragment-shader mode; nullptr for a mode without one (full-data modes, or a
// registered mode whose pass was not registered).
const ModePass* modePass(RenderMode m);
// For tests and extensions, with the mode's table row (registerMode): adds or replaces its pass.
void registerModePass(RenderMode m, std::shared_ptr<const ModePass> pass);
void unregisterModePass(RenderMode m);

} // namespace mvr
