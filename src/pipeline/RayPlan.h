#pragma once
// The analytic rays of one full-data frame (docs/decisions.md D3): one entry per pixel whose ray hits the
// clipped box, in progressive order (see RayPlanner). Sample i of a ray lies at
// origin + (tEnter + i·step)·dir for i = 0 … samples−1 and stands for the segment
// [t_i, min(t_i + step, tExit)] — the same lattice and count (core/RayGeometry sampleCount) that
// the planner reserves, the collectors sample and the compositors walk, so they cannot disagree
// (the reference plugin's could, D3).
#include "pipeline/ViewSpec.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

struct PlannedRay {
    glm::dvec3 origin{0.0}, dir{0.0}; // dir has unit length; origin on the camera's near plane
    double tEnter = 0.0, tExit = 0.0;
    std::int64_t firstSample = 0; // offset of sample 0 in the frame's flat per-sample arrays
    std::int32_t pixel = 0;       // y·width + x, row 0 = top
    std::int32_t samples = 0;     // ≥ 1

    glm::dvec3 samplePosition(std::int64_t i, double step) const { return origin + (tEnter + double(i) * step) * dir; }
    double sampleT(std::int64_t i, double step) const { return tEnter + double(i) * step; }
    // Opacity-correction length of sample i: min(step, tExit − t_i), as in the basic modes.
    double segmentLength(std::int64_t i, double step) const {
        const double t = sampleT(i, step);
        return tExit - t < step ? tExit - t : step;
    }
};

struct RayPlan {
    ViewSpec view;
    std::vector<PlannedRay> rays; // progressive order; firstSample is the running sum in this order
    std::int64_t totalSamples = 0;
    std::int64_t pixels() const { return std::int64_t(view.width) * view.height; }
    bool empty() const { return rays.empty(); }
};

} // namespace mvr::pipeline
