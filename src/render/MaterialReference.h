#pragma once
// The CPU oracle of the two-step material modes (material-nn, material-embedded, material-mc,
// material-surfacenets): the same per-ray algorithms as shaders/modes/material_*.frag and the
// shared includes (two_step.glsl, dda.glsl, material_surface.glsl, triangle_hit.glsl,
// surface_net.glsl; material-surfacenets' ray is in MaterialReferenceSurfaceNets.cpp). As in ReferenceRenderer, the ray set-up and
// the grid traversal (which cells a ray visits and where it crosses their boundaries) are
// evaluated in float with the shader's expressions, so both walk the same cells and samples;
// material lookups at interpolated positions, bisection, normals, shading and compositing are
// double precision.
#include "core/Camera.h"
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "core/derived/SurfaceNets.h"
#include "render/ModePass.h"
#include "render/ReferenceRenderer.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace mvr {

namespace material {

inline constexpr double kShadeMinAlpha = 0.01;
inline const glm::dvec3 kPhongNN{0.1, 0.9, 128.0};
inline const glm::dvec3 kPhongSmooth{0.1, 1.0, 64.0};

// shaders/common/dda.glsl in float.
struct Dda {
    static constexpr float kMinSegment = 1e-4f;
    static constexpr float kFar = 3.0e38f;
    glm::ivec3 cell{0}, stepDir{0};
    glm::vec3 tNext{0.f}, tDelta{0.f};
    float t = 0.f, len = 0.f;
    int axis = -1;

    void init(const glm::vec3& p0, const glm::vec3& dir, float length, float offset);
    float segmentEnd() const;
    void advance();
    glm::dvec3 faceNormal(const glm::dvec3& fallback) const;
};

// Orthonormal e1, e2 ⟂ d for every unit d (Duff et al. 2017).
void orthonormalBasis(const glm::dvec3& d, glm::dvec3& e1, glm::dvec3& e2);
// Probe direction k ∈ {0,1,2}: e1 rotated by k·120° about the ray.
glm::dvec3 probeDirection(const glm::dvec3& e1, const glm::dvec3& e2, int k);
// Phong with the light at the eye, k = (ambient, diffuse, exponent), clamped to [0,1].
glm::dvec3 phongHeadlight(const glm::dvec3& c, const glm::dvec3& pos, const glm::dvec3& n, const glm::dvec3& eye,
                          const glm::dvec3& k);
inline int clutter3(int prev, int cur, int next) { return (cur != prev && cur != next) ? prev : cur; }
inline bool isSpike5(int m0, int m1, int m2, int m3, int m4) {
    return m0 == m1 && m3 == m4 && m2 != m1 && m2 != m3;
}
// material_surface.glsl, for any way of classifying a position (material-embedded: interpolated
// embedding → ID; material-full later: its own). `materialAt` is the sample classifier,
// `nnMaterial` the clutter fallback (the material of the voxel containing the position).
using MaterialFn = std::function<int(const glm::dvec3&)>;
// Bisection (docs/decisions.md K4) along low → low + k·stepVec, k ≤ 6; nullopt when no change is found.
std::optional<glm::dvec3> findSurface(const MaterialFn& materialAt, glm::dvec3 low, const glm::dvec3& stepVec,
                                      int iterations, double bias);
// Three-probe normal (K4, with the fixes of D13), facing the viewer; nullopt when ≥ 2 probes fail
// or the probe triangle is degenerate.
std::optional<glm::dvec3> estimateNormal(const MaterialFn& materialAt, const MaterialFn& nnMaterial, bool clutter,
                                         const glm::dvec3& surfacePos, const glm::dvec3& dir, double stepLen,
                                         int cur, int w0, int w1, int w3, int w4);

// The "other" material of a marching-cubes cell: the most frequent corner material that differs
// from `current`, ties to the lowest ID; -1 when every corner is `current`.
int majorityOther(const std::array<int, 8>& corners, int current);

// Front-to-back compositor of the two-step sequence (two_step.glsl).
struct TwoStepCompositor {
    const TransitionImage* table = nullptr;
    double ertThreshold = 0.99;
    bool shading = false;
    glm::dvec4 acc{0.0};
    int cur = 0;
    glm::dvec4 interior{0.0};

    glm::dvec4 color(int from, int to) const;
    void begin(int m);
    bool done() const { return acc.a >= ertThreshold; }
    bool wantsShading(const glm::dvec4& c) const { return shading && c.a > kShadeMinAlpha; }
    void cross(int to, const glm::dvec4& c);
    void interiorOver(double len);
};

} // namespace material

// One interface event of a ray: the crossing from material `from` into `to` at `pos`, with the
// normal the mode shades it with (unit, facing the viewer) — what the surface-accuracy measure and
// the multi-material tests read.
struct MaterialCrossing {
    int from = 0, to = 0;
    glm::dvec3 pos{0.0}, normal{0.0};
};

class MaterialReference : public ModeOracle {
public:
    // Throws InputError for a scene without data or a mode other than the three two-step modes.
    explicit MaterialReference(const Scene& scene);

    // Straight RGBA after the background, row 0 = top (like Renderer::readFloat()).
    // Accumulated (premultiplied-free, straight) colour of one pixel before the background;
    // ReferenceRenderer applies the background and loops over pixels.
    glm::dvec4 accumulate(const Camera& camera, int px, int py, int width, int height) const override;

    // Every interface event of one pixel's ray, in order, up to early ray termination
    // (material-mc and material-surfacenets; InputError for the other modes).
    std::vector<MaterialCrossing> crossings(const Camera& camera, int px, int py, int width, int height) const;

    // Pieces, public for tests.
    int voxelMaterial(const glm::ivec3& v) const; // clamped to the volume
    int materialAt(const glm::dvec3& p) const;    // material-embedded: interpolated position → ID
    int nnMaterial(const glm::dvec3& p) const { return voxelMaterial(glm::ivec3(glm::floor(p))); }
    // Bisection (docs/decisions.md K4); nullopt when no material change is found within 6 steps.
    std::optional<glm::dvec3> findSurface(glm::dvec3 low, const glm::dvec3& stepVec, int iterations,
                                          double bias) const;
    // Three-probe normal (K4, fixed as in D13); nullopt when ≥ 2 probes fail or the triangle is degenerate.
    std::optional<glm::dvec3> estimateNormal(const glm::dvec3& surfacePos, const glm::dvec3& dir, double stepLen,
                                             int cur, int w0, int w1, int w3, int w4) const;
    const std::vector<std::uint8_t>& materials() const { return materials_; }
    const SurfaceNet& surfaceNet() const { return net_; } // material-surfacenets only

private:
    glm::dvec4 castNN(const FloatRay& r, const glm::dvec3& eye) const;
    glm::dvec4 castEmbedded(const FloatRay& r, const glm::dvec3& eye) const;
    glm::dvec4 castMC(const FloatRay& r, const glm::dvec3& eye, std::vector<MaterialCrossing>* log = nullptr) const;
    glm::dvec4 castSN(const FloatRay& r, const glm::dvec3& eye, std::vector<MaterialCrossing>* log = nullptr) const;
    material::TwoStepCompositor compositor() const;
    glm::dvec3 entryNormal(const FloatRay& r) const;

    const Scene& scene_;
    RenderMode mode_;
    glm::ivec3 size_{0};
    glm::vec3 boxLo_{0.f}, boxHi_{0.f};
    MaterialIdImage ids_;
    TransitionImage transitions_;
    std::vector<std::uint8_t> materials_; // per voxel (clutter-cleaned for material-mc/-surfacenets with clutter removal)
    SurfaceNet net_;                      // material-surfacenets only
    std::vector<float> embedding_;        // (u·o, v·o, o, 0) per voxel, material-embedded only
};

} // namespace mvr
