#pragma once
// The CPU oracle of the `full` mode for whole images (tests/render's regression cases): the planned
// rays (pipeline/RayPlanner: the geometry, as the shaders' ray set-up is for the fragment modes),
// each sample's D-vector interpolated (pipeline/CpuSampleCollector::sampleAt), positioned by the
// plain brute-force estimator (PlainEstimator.h), coloured by the oracle's own colour TF
// (ClassificationOracle.h) and composited front to back with the exact opacity correction and
// early ray termination, in double. No index, no strategies (tight cells, corner seeds, fields,
// waves): the image the full-data pipeline approximates.
#include "core/Camera.h"
#include "core/Scene.h"

#include <vector>

namespace mvr::oracle {

// Straight RGBA after the background, row 0 = top (like Renderer::readFloat()). Throws InputError
// for a scene without data or a mode other than `full`.
std::vector<float> renderFullData(const Scene& scene, const Camera& camera, int width, int height);

} // namespace mvr::oracle
