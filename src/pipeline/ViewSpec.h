#pragma once
// Everything that decides which rays a full-data frame casts and where its samples lie: camera,
// image size, clip box, step and the volume's extent. Two equal ViewSpecs give bit-identical ray
// plans, so the ViewSpec is the geometric half of the position-cache key (PositionCacheKey).
#include "core/Camera.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

namespace mvr::pipeline {

struct ViewSpec {
    Camera camera;
    int width = 0, height = 0;
    glm::dvec3 clipMin{0.0}, clipMax{1.0}; // normalised clip box
    double step = 0.5;                     // voxels
    VolumeSize volumeSize;

    bool operator==(const ViewSpec&) const = default;
};

} // namespace mvr::pipeline
