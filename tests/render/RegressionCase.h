#pragma once
// One render regression case, read from tests/render/cases/<name>.json (format: README.md).
// The case only describes *what* to render; scene settings and cameras are parsed by the scene
// reader itself (sceneFromJson), so every settings key and mode the scene format knows — present
// or added later — works in a case without changes here.
#include "Tolerance.h"

#include "core/Camera.h"
#include "core/Scene.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace mvr::test {

// One rendering of a case: the scene with the case's settings (and this variant's overrides)
// applied. Every variant of a case must match the same reference image.
struct CaseVariant {
    std::string label;           // "" for the first variant, "variant<k>" after it (file names)
    nlohmann::json overrides;    // the variant's settings overrides (for messages), {} if none
    Scene scene;
    Camera camera;
};

struct RegressionCase {
    std::string name;            // the case file's stem
    std::filesystem::path file;
    std::string description;
    std::string reference;       // reference image stem (default: name)
    int width = 0, height = 0;
    Tolerance tolerance;
    bool oracle = false;
    Tolerance oracleTolerance;
    std::vector<CaseVariant> variants; // at least one
};

inline constexpr int kMaxCaseExtent = 256; // regression renders must stay fast on llvmpipe

// Reads the case and builds its scenes (loading a scene file's data or generating the phantom).
// Throws InputError naming the case file and key.
RegressionCase loadCase(const std::filesystem::path& file, const TolerancePresets& presets);

// The orbit camera of a case: around the volume centre at distance_factor · (largest extent),
// azimuth about +y from +z towards +x, elevation towards +y. (0, 0, 2) was the scene default framing
// before Camera::framing fitted a three-quarter view.
Camera orbitCamera(VolumeSize size, double azimuthDeg, double elevationDeg, double distanceFactor);

} // namespace mvr::test
