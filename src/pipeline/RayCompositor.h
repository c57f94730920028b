#pragma once
// Composites one planned ray from its cached per-sample positions — the CPU side of the full-data
// modes' compositing, used for early-ray-termination decisions during a run (waves), for the
// re-check of retired rays after a TF edit, and as the oracle the GPU compositor is tested
// against. Conventions are the basic modes' (ReferenceRenderer / raymarch.glsl): front-to-back,
// straight colours, α' = 1 − (1 − α)^len with len = min(Δ, tExit − t_i), termination once the
// accumulated α ≥ ertThreshold, background composited last (by the caller).
//
// Incremental: `advance` composites as far as the known prefix allows and can be called again as
// more samples become known; calling it once with everything known gives the same result.
#include "pipeline/RayPlan.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstdint>

namespace mvr::pipeline {

// Position markers in the cache (real positions are in [0,1]²).
inline constexpr float kAirPosition = -1.f;        // the sample is air (masked footprint, no neighbour)
inline constexpr float kUnresolvedPosition = -2.f; // not computed yet
inline bool isAir(const glm::vec2& p) { return p.x < 0.f; }

struct CompositeState {
    glm::dvec4 acc{0.0};  // premultiplied accumulated colour, alpha
    std::int32_t next = 0; // first sample (colour) / window centre (material) not composited yet
    // material-full: (clutter-corrected) ids of the two samples before `next` (−1 before the
    // first call) and the ray's current material.
    std::int32_t prev2 = -1, prev1 = -1, current = 0;
    bool terminated = false; // reached the ERT threshold: nothing after can change the pixel
};

class RayCompositor {
public:
    virtual ~RayCompositor();
    // Composites what `known` samples (positions pos[0 … known−1] of `ray`) determine; `complete`
    // says the ray has no more samples (known == ray.samples).
    void advance(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                 bool complete) const {
        advanceTo(s, ray, pos, known, complete, ert_);
    }
    // The same, terminating at accumulated α ≥ `ert` instead of ertThreshold() (the pipeline's
    // retirement, FullDataParams::retireFactor). One state must always see the same `ert`.
    virtual void advanceTo(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                           bool complete, double ert) const = 0;
    double step() const { return step_; }
    double ertThreshold() const { return ert_; }

    // The whole ray; `known` < ray.samples composites a prefix (incomplete).
    glm::dvec4 composite(const PlannedRay& ray, const glm::vec2* pos, std::int32_t known) const {
        CompositeState s;
        advance(s, ray, pos, known, known >= ray.samples);
        return s.acc;
    }

protected:
    RayCompositor(double step, double ertThreshold) : step_(step), ert_(ertThreshold) {}
    double step_, ert_;
};

} // namespace mvr::pipeline
