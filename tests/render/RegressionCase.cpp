#include "RegressionCase.h"

#include "core/Error.h"
#include "core/Phantom.h"
#include "core/RenderMode.h"
#include "core/StrictJson.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace mvr::test {

using nlohmann::json;

namespace {

json vec3Json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

// The phantom in memory, with the camera `mvr phantom` writes into its scene.json, so a phantom
// case looks like the phantom does everywhere else.
Scene phantomScene(StrictObject o) {
    PhantomParams p;
    p.size = o.integer("size", 1, 512);
    p.dims = o.integer("dims", 1, 4096, p.dims);
    p.seed = std::uint64_t(o.integer("seed", 0, 1 << 30, int(p.seed)));
    o.finish();
    // The material matrix the cases' reference images were made with (core/Phantom.h).
    p.materials = PhantomMaterials::OpaqueShell;
    Phantom ph = makePhantom(p);
    Scene s;
    s.name = "phantom-" + std::to_string(p.size) + "-d" + std::to_string(p.dims) + "-s" + std::to_string(p.seed);
    // Placeholders: sceneFromJson wants file names, but the data never comes from files.
    s.files = {"<phantom volume>", "", "<phantom embedding>"};
    s.tf = ph.tf;
    Camera cam;
    cam.target = glm::dvec3(p.size / 2.0);
    cam.eye = cam.target + glm::dvec3(1.1, 0.8, 1.6) * double(p.size);
    s.camera = cam;
    s.volume = std::make_shared<Volume>(std::move(ph.volume));
    s.embedding = std::make_shared<Embedding>(std::move(ph.embedding));
    return s;
}

Scene baseScene(StrictObject o, const std::filesystem::path& caseDir) {
    if (o.has("phantom") == o.has("file"))
        o.fail("phantom", "exactly one of scene.phantom {size, dims, seed} or scene.file \"path\"");
    if (o.has("phantom")) {
        Scene s = phantomScene(o.object("phantom"));
        o.finish();
        return s;
    }
    const std::filesystem::path f(o.string("file"));
    o.finish();
    return loadScene(f.is_absolute() ? f : caseDir / f);
}

// The case camera as a scene-JSON camera object: given as such, or derived from `orbit`.
json cameraJson(const json& v, const Scene& base, const std::string& source) {
    if (!v.is_object() || !v.contains("orbit")) return v; // validated by sceneFromJson
    StrictObject o(v, "camera", source);
    const json& orbit = o.at("orbit");
    if (!orbit.is_array() || orbit.size() != 3)
        o.fail("orbit", "[azimuth_deg, elevation_deg, distance_factor]", jsonTypeName(orbit));
    const double az = StrictObject::numberValue(orbit[0], "camera.orbit[0]", source, -360.0, 360.0);
    const double el = StrictObject::numberValue(orbit[1], "camera.orbit[1]", source, -89.0, 89.0);
    const double dist = StrictObject::numberValue(orbit[2], "camera.orbit[2]", source, 1e-3, 100.0);
    const Camera c = orbitCamera(base.volume->size(), az, el, dist);
    json j{{"eye", vec3Json(c.eye)}, {"target", vec3Json(c.target)}, {"up", vec3Json(c.up)}};
    if (o.has("fov_y_deg")) j["fov_y_deg"] = o.number("fov_y_deg", 1e-3, 179.0);
    if (o.has("near")) j["near"] = o.number("near", 1e-6, 1e9);
    o.finish();
    return j;
}

// The case's settings (and a variant's) applied the only way the project parses settings: by
// putting them into the base scene's JSON and reading it back with sceneFromJson.
Scene withOverrides(const Scene& base, const json& settings, const json& variant, const json* camera,
                    const std::string& source) {
    json j = sceneToJson(base);
    for (const json* patch : {&settings, &variant}) {
        if (patch->is_null()) continue;
        // Key by key, replacing whole values (no deep merge): an object such as full_data then
        // applies its "preset" first, exactly as it would in a scene file.
        for (const auto& [key, value] : patch->items()) j["settings"][key] = value;
    }
    if (camera) j["camera"] = *camera;
    Scene s = sceneFromJson(j, source);
    s.baseDir = base.baseDir;
    s.volume = base.volume;
    s.embedding = base.embedding;
    s.tf = base.tf; // not overridable by a case; keep the exact object (no JSON round trip)
    s.settings.validate(source, s.volume->dims());
    return s;
}

} // namespace

Camera orbitCamera(VolumeSize size, double azimuthDeg, double elevationDeg, double distanceFactor) {
    Camera c;
    c.target = glm::dvec3(size.x, size.y, size.z) * 0.5;
    const double extent = std::max({size.x, size.y, size.z, 1});
    const double az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
    const glm::dvec3 dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    c.eye = c.target + dir * (distanceFactor * extent);
    c.up = {0.0, 1.0, 0.0};
    return c;
}

RegressionCase loadCase(const std::filesystem::path& file, const TolerancePresets& presets) {
    const std::string source = file.string();
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(source, "", "a readable case file");
    json j;
    try {
        j = json::parse(in);
    } catch (const json::parse_error& e) {
        throw InputError(source, "<syntax>", "valid JSON", e.what());
    }
    if (!j.is_object()) throw InputError(source, "", "a JSON object", jsonTypeName(j));
    StrictObject o(j, "", source);

    RegressionCase c;
    c.file = file;
    c.name = file.stem().string();
    c.description = o.string("description", "");
    c.reference = o.string("reference", c.name);

    const json& size = o.at("size");
    if (!size.is_array() || size.size() != 2) o.fail("size", "[width, height]", jsonTypeName(size));
    c.width = int(StrictObject::numberValue(size[0], "size[0]", source, 1, kMaxCaseExtent));
    c.height = int(StrictObject::numberValue(size[1], "size[1]", source, 1, kMaxCaseExtent));
    if (double(c.width) != size[0].get<double>() || double(c.height) != size[1].get<double>())
        o.fail("size", "integer pixel counts");

    c.tolerance = toleranceFromJson(o.has("tolerance") ? o.at("tolerance") : json("default"), presets, "tolerance",
                                    source);
    c.oracle = o.boolean("oracle", false);
    const bool ownOracleTolerance = o.has("oracle_tolerance");
    if (ownOracleTolerance)
        c.oracleTolerance = toleranceFromJson(o.at("oracle_tolerance"), presets, "oracle_tolerance", source);

    const Scene base = baseScene(o.object("scene"), file.parent_path());
    const json settings = o.has("settings") ? o.at("settings") : json();
    if (!settings.is_null() && !settings.is_object()) o.fail("settings", "an object of scene settings");
    json camera;
    if (o.has("camera")) camera = cameraJson(o.at("camera"), base, source);
    json variants = o.has("variants") ? o.at("variants") : json::array({json::object()});
    if (!variants.is_array() || variants.empty()) o.fail("variants", "a non-empty array of settings objects");
    o.finish();

    for (std::size_t k = 0; k < variants.size(); ++k) {
        if (!variants[k].is_object())
            throw InputError(source, "variants[" + std::to_string(k) + "]", "an object of scene settings",
                             jsonTypeName(variants[k]));
        CaseVariant v;
        v.label = k == 0 ? "" : "variant" + std::to_string(k);
        v.overrides = variants[k];
        v.scene = withOverrides(base, settings, variants[k], camera.is_null() ? nullptr : &camera,
                                source + (k ? " (variants[" + std::to_string(k) + "])" : ""));
        v.camera = v.scene.effectiveCamera();
        c.variants.push_back(std::move(v));
    }
    // The oracle rule by default: the preset "oracle-<family>" of the first variant's mode family
    // (tolerances.json: the GPU-vs-oracle agreement measured per family, with a small margin),
    // else "oracle", else 2/255 on ≥ 99.9 % with no pixel over 8/255.
    if (!ownOracleTolerance) {
        const RenderMode mode = c.variants.front().scene.settings.mode;
        const std::string family = "oracle-" + std::string(modeFamilyName(modeInfo(mode).family));
        if (auto it = presets.find(family); it != presets.end()) c.oracleTolerance = it->second;
        else if (auto any = presets.find("oracle"); any != presets.end()) c.oracleTolerance = any->second;
        else c.oracleTolerance = {"oracle", 2.0, 0.001, 8.0, -1.0};
    }
    return c;
}

} // namespace mvr::test
