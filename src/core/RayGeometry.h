#pragma once
// Analytic ray set-up shared by the GPU shaders (mirrored in shaders/common/ray_setup.glsl), the
// CPU oracle and the full-data ray planner (docs/decisions.md D3), so planned and sampled counts agree.
//
// A ray o + t·d (|d| = 1, o on the camera's near plane) is clipped against the box
// [lo, hi] = [clipMin·size, clipMax·size] (voxel units) by a slab test that never divides by zero:
// an axis with |d_i| < kParallelEps is treated as parallel and only tests lo_i ≤ o_i ≤ hi_i.
// t is clamped to ≥ 0 (the near plane), so a camera inside the volume starts sampling at the near
// plane. Samples lie at t_i = tEnter + i·Δ for i = 0 … n−1 with n = ceil((tExit − tEnter)/Δ);
// sample i stands for the segment [t_i, min(t_i + Δ, tExit)].
#include <glm/vec3.hpp>

#include <cstdint>

namespace mvr {

struct RaySpan {
    double tEnter = 0.0, tExit = 0.0;
    bool hit = false;
    double length() const { return hit ? tExit - tEnter : 0.0; }
};

constexpr double kParallelEps = 1e-12;
// Spans shorter than this are misses (grazing a box edge); same constant in GLSL.
constexpr double kMinSpan = 1e-6;

RaySpan intersectBox(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& lo, const glm::dvec3& hi);

// Number of samples for a span and step (0 for a miss).
std::int64_t sampleCount(const RaySpan& span, double step);

// The clip box in voxel units.
struct ClipBox {
    glm::dvec3 lo, hi;
};
ClipBox clipBoxVoxels(const glm::dvec3& size, const glm::dvec3& clipMin, const glm::dvec3& clipMax);

// The voxel holding p among those the clip box [lo, hi] (the float values the shaders get)
// overlaps, clamped to the volume: a sample on a clip face at a voxel boundary never takes the
// clipped-away voxel beyond it (ray_setup.glsl's voxelInClip, the same float arithmetic).
glm::ivec3 voxelInClip(const glm::vec3& p, const glm::vec3& lo, const glm::vec3& hi, const glm::ivec3& size);

} // namespace mvr
