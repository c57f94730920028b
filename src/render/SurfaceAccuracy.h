#pragma once
// Surface accuracy of the surface modes (material-mc, material-surfacenets) against an analytic
// sphere: for every pixel whose ray meets the sphere, the first crossing out of air that the
// mode's CPU oracle finds (MaterialReference::crossings) — its distance to the sphere and the
// angle between the mode's shading normal there and the sphere's true normal. The phantom's outer
// shell (core/Phantom.cpp) is such a sphere: centre N/2, radius 0.85·N/2 in voxel units.
#include "core/Camera.h"
#include "core/Scene.h"

#include <glm/vec3.hpp>

#include <cstdint>

namespace mvr {

struct SurfaceAccuracy {
    std::int64_t rays = 0;     // pixels whose ray meets the sphere
    std::int64_t hits = 0;     // of those, with a crossing out of air
    double meanDistance = 0.0; // voxels, |‖p − centre‖ − radius| over the hits
    double maxDistance = 0.0;
    double meanAngleDeg = 0.0; // between the shading normal and the outward sphere normal at p
};

// Throws InputError for a scene whose mode is not material-mc or material-surfacenets.
SurfaceAccuracy sphereSurfaceAccuracy(const Scene& scene, const Camera& camera, int width, int height,
                                      const glm::dvec3& centre, double radius);

} // namespace mvr
