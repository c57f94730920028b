#include "core/Scene.h"

#include "core/SettingsSchema.h"
#include "core/StrictJson.h"
#include "core/io/AtomicFile.h"
#include "core/io/BinaryFile.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace mvr {

using nlohmann::json;

namespace {

json rgbaJson(const Rgba& c) { return json::array({c.r, c.g, c.b, c.a}); }
json vecJson(const glm::dvec2& v) { return json::array({v.x, v.y}); }
json vecJson(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

AlphaGradient gradientFromJson(StrictObject o) {
    AlphaGradient g;
    g.enabled = o.boolean("enabled", true);
    const std::string type = o.string("type", "band");
    if (type == "band")
        g.type = GradientType::Band;
    else if (type == "radial")
        g.type = GradientType::Radial;
    else
        o.fail("type", "\"band\" or \"radial\"", "\"" + type + "\"");
    g.xOffset = o.number("x_offset", -1.0, 1.0, 0.0);
    g.yOffset = o.number("y_offset", -1.0, 1.0, 0.0);
    g.width = o.number("width", 0.1, 5.0, 1.0);
    g.height = o.number("height", 0.1, 5.0, 1.0);
    g.rotationDeg = o.number("rotation_deg", 0.0, 90.0, 0.0);
    o.finish();
    return g;
}

json gradientToJson(const AlphaGradient& g) {
    return json{{"enabled", g.enabled},          {"type", g.type == GradientType::Band ? "band" : "radial"},
                {"x_offset", g.xOffset},         {"y_offset", g.yOffset},
                {"width", g.width},              {"height", g.height},
                {"rotation_deg", g.rotationDeg}};
}

constexpr double kCoordLimit = 1e6; // region coordinates may leave [0,1] but not absurdly

TfRegion regionFromJson(StrictObject o) {
    TfRegion r;
    r.name = o.string("name", "");
    const std::string shape = o.string("shape");
    if (shape == "rectangle") {
        r.shape = RegionShape::Rectangle;
        r.rectMin = o.vec2("min", -kCoordLimit, kCoordLimit);
        r.rectMax = o.vec2("max", -kCoordLimit, kCoordLimit);
        if (!(r.rectMin.x < r.rectMax.x && r.rectMin.y < r.rectMax.y))
            o.fail("max", "a rectangle with min < max on both axes");
    } else if (shape == "polygon") {
        r.shape = RegionShape::Polygon;
        const json& pts = o.at("points");
        if (!pts.is_array() || pts.size() < 3) o.fail("points", "an array of at least 3 [x, y] points", jsonTypeName(pts));
        for (std::size_t i = 0; i < pts.size(); ++i)
            r.polygon.push_back(StrictObject::vec2Value(pts[i], o.keyPath("points") + "[" + std::to_string(i) + "]",
                                                        o.file(), -kCoordLimit, kCoordLimit));
    } else {
        o.fail("shape", "\"rectangle\" or \"polygon\"", "\"" + shape + "\"");
    }
    if (o.has("color")) r.color = StrictObject::rgbaValue(o.at("color"), o.keyPath("color"), o.file());
    if (o.has("gradient")) r.gradient = gradientFromJson(o.object("gradient"));
    r.hidden = o.boolean("hidden", false);
    o.finish();
    return r;
}

json regionToJson(const TfRegion& r) {
    json j;
    if (!r.name.empty()) j["name"] = r.name;
    if (r.shape == RegionShape::Rectangle) {
        j["shape"] = "rectangle";
        j["min"] = vecJson(r.rectMin);
        j["max"] = vecJson(r.rectMax);
    } else {
        j["shape"] = "polygon";
        json pts = json::array();
        for (const auto& p : r.polygon) pts.push_back(vecJson(p));
        j["points"] = pts;
    }
    j["color"] = rgbaJson(r.color);
    j["gradient"] = gradientToJson(r.gradient);
    if (r.hidden) j["hidden"] = true; // written only when set: shown regions read as before
    return j;
}

TransferFunction tfFromJson(StrictObject o) {
    TransferFunction tf;
    if (o.has("regions")) {
        const json& regions = o.at("regions");
        const std::string path = o.keyPath("regions");
        if (!regions.is_array()) throw InputError(o.file(), path, "an array of regions", jsonTypeName(regions));
        if (regions.size() > std::size_t(TransferFunction::kMaxRegions))
            throw InputError(o.file(), path, "at most " + std::to_string(TransferFunction::kMaxRegions) + " regions",
                             std::to_string(regions.size()));
        for (std::size_t i = 0; i < regions.size(); ++i) {
            const std::string p = path + "[" + std::to_string(i) + "]";
            TfRegion r = regionFromJson(StrictObject(regions[i], p, o.file()));
            try {
                tf.addRegion(std::move(r));
            } catch (const std::invalid_argument& e) {
                throw InputError(o.file(), p, "a valid region", e.what());
            }
        }
    }
    if (o.has("global_alpha")) {
        StrictObject g = o.object("global_alpha");
        GlobalAlpha ga;
        ga.enabled = g.boolean("enabled", false);
        ga.value = float(g.number("value", 0.0, 1.0, ga.value));
        g.finish();
        tf.setGlobalAlpha(ga);
    }
    if (o.has("transitions")) {
        const json& t = o.at("transitions");
        const std::string path = o.keyPath("transitions");
        // A table without the regions it has rows for is missing its regions, not a wrong table.
        if (!o.has("regions") && t.is_array() && t.size() > 1)
            throw InputError(o.file(), o.keyPath("regions"),
                             "the " + std::to_string(t.size() - 1) + " regions the transitions table has rows for (" +
                                 std::to_string(t.size()) + " rows = regions + 1 for air)",
                             "no regions");
        const std::size_t order = std::size_t(tf.regionCount() + 1);
        if (!t.is_array() || t.size() != order)
            throw InputError(o.file(), path, std::to_string(order) + " rows (regions + 1 for air)",
                             t.is_array() ? std::to_string(t.size()) + " rows" : jsonTypeName(t));
        MaterialTransitionTable table(tf.regionCount());
        for (std::size_t from = 0; from < order; ++from) {
            const json& row = t[from];
            const std::string rp = path + "[" + std::to_string(from) + "]";
            if (!row.is_array() || row.size() != order)
                throw InputError(o.file(), rp, std::to_string(order) + " cells",
                                 row.is_array() ? std::to_string(row.size()) + " cells" : jsonTypeName(row));
            for (std::size_t to = 0; to < order; ++to)
                table.set(int(from), int(to),
                          StrictObject::rgbaValue(row[to], rp + "[" + std::to_string(to) + "]", o.file()));
        }
        tf.setTransitions(table);
    } else {
        // A scene without a matrix keeps the transparent one it always had (its material modes
        // look as before); regions added later get linked defaults (TransferFunction::addRegion).
        tf.setTransitions(MaterialTransitionTable(tf.regionCount()));
    }
    o.finish();
    return tf;
}

json tfToJson(const TransferFunction& tf) {
    json regions = json::array();
    for (const auto& r : tf.regions()) regions.push_back(regionToJson(r));
    json table = json::array();
    const auto& t = tf.transitions();
    for (int from = 0; from < t.order(); ++from) {
        json row = json::array();
        for (int to = 0; to < t.order(); ++to) row.push_back(rgbaJson(t.at(from, to)));
        table.push_back(row);
    }
    return json{{"regions", regions},
                {"global_alpha", {{"enabled", tf.globalAlpha().enabled}, {"value", tf.globalAlpha().value}}},
                {"transitions", table}};
}

Camera cameraFromJson(StrictObject o) {
    Camera c;
    constexpr double L = 1e9;
    c.eye = o.vec3("eye", -L, L);
    c.target = o.vec3("target", -L, L);
    c.up = o.vec3("up", -L, L, c.up);
    c.fovYDeg = o.number("fov_y_deg", 1e-3, 179.0, c.fovYDeg);
    c.nearPlane = o.number("near", 1e-6, L, c.nearPlane);
    c.farPlane = o.number("far", 1e-6, L, c.farPlane);
    o.finish();
    c.validate(o.file());
    return c;
}

json cameraToJson(const Camera& c) {
    return json{{"eye", vecJson(c.eye)},         {"target", vecJson(c.target)}, {"up", vecJson(c.up)},
                {"fov_y_deg", c.fovYDeg},        {"near", c.nearPlane},         {"far", c.farPlane}};
}

VolumeRegion volumeRegionFromJson(StrictObject o) {
    VolumeRegion r;
    auto ivec = [&](const char* key, double lo, const glm::ivec3& fallback) {
        if (!o.has(key)) return fallback;
        const glm::dvec3 v = o.vec3(key, lo, double(Volume::kMaxExtent));
        for (int a = 0; a < 3; ++a)
            if (v[a] != std::floor(v[a])) o.fail(key, "three whole voxel coordinates", std::to_string(v[a]));
        return glm::ivec3(v);
    };
    r.min = ivec("min", 0.0, r.min);
    r.max = ivec("max", -1.0, r.max);
    r.downsample = o.integer("downsample", 1, VolumeRegion::kMaxDownsample, 1);
    o.finish();
    return r;
}

json volumeRegionToJson(const VolumeRegion& r) {
    return json{{"min", {r.min.x, r.min.y, r.min.z}}, {"max", {r.max.x, r.max.y, r.max.z}}, {"downsample", r.downsample}};
}

} // namespace

std::filesystem::path Scene::resolve(const std::string& file) const {
    const std::filesystem::path p(file);
    return p.is_absolute() ? p : baseDir / p;
}

Camera Scene::effectiveCamera(double aspect) const {
    if (camera) return *camera;
    return volume ? Camera::framing(*volume, aspect) : Camera::framing(VolumeSize{1, 1, 1}, aspect);
}

bool Scene::sameDescription(const Scene& o) const {
    return name == o.name && files == o.files && region == o.region && tf == o.tf && camera == o.camera &&
           settings == o.settings;
}

Scene sceneFromJson(const json& j, const std::string& source) {
    StrictObject root(j, "", source);
    // Any integer is read, so that a wrong one is told the one valid version (not a range).
    const int version = root.integer("mvr_scene", std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
    if (version != Scene::kVersion)
        root.fail("mvr_scene", "schema version " + std::to_string(Scene::kVersion), std::to_string(version));
    Scene s;
    s.name = root.string("name", "");
    {
        StrictObject v = root.object("volume");
        s.files.volume = v.string("file");
        s.files.mask = v.string("mask", "");
        if (v.has("region")) s.region = volumeRegionFromJson(v.object("region"));
        v.finish();
    }
    {
        StrictObject e = root.object("embedding");
        s.files.embedding = e.string("file");
        e.finish();
    }
    if (root.has("transfer_function")) s.tf = tfFromJson(root.object("transfer_function"));
    if (root.has("camera")) s.camera = cameraFromJson(root.object("camera"));
    if (root.has("settings")) s.settings = settingsFromJson(root.object("settings"));
    root.finish();
    return s;
}

json sceneToJson(const Scene& s) {
    json j;
    j["mvr_scene"] = Scene::kVersion;
    if (!s.name.empty()) j["name"] = s.name;
    j["volume"] = json{{"file", s.files.volume}};
    if (!s.files.mask.empty()) j["volume"]["mask"] = s.files.mask;
    if (!s.region.whole()) j["volume"]["region"] = volumeRegionToJson(s.region);
    j["embedding"] = json{{"file", s.files.embedding}};
    j["transfer_function"] = tfToJson(s.tf);
    if (s.camera) j["camera"] = cameraToJson(*s.camera);
    j["settings"] = settingsToJson(s.settings);
    return j;
}

void loadSceneData(Scene& s) {
    // Only the region is read where the format allows (io::readVolume); mask and embedding are
    // of the whole volume and cropped to it here.
    const auto volumePath = s.resolve(s.files.volume);
    VolumeSize full;
    auto volume = std::make_shared<Volume>(io::readVolume(volumePath, s.region, io::VolumeFormat::Auto, &full));
    if (!s.files.mask.empty()) {
        const auto maskPath = s.resolve(s.files.mask);
        volume->setMask(extractRegion(io::readMask(maskPath, full), full, s.region, volumePath.string()), maskPath.string());
    }
    // readEmbedding refuses a wrong N from the file's header already, before reading the points.
    auto embedding = std::make_shared<Embedding>(io::readEmbedding(s.resolve(s.files.embedding), full.voxels()));
    // The region's embedding points; the embedding keeps the whole embedding's bounds, so the
    // TF's regions mean what they meant (VolumeRegion.h).
    if (!s.region.whole())
        embedding = std::make_shared<Embedding>(extractRegion(*embedding, full, s.region, volumePath.string()));
    s.volume = std::move(volume);
    s.embedding = std::move(embedding);
    checkSceneData(s, s.resolve(s.files.volume).string());
}

void checkSceneData(const Scene& s, const std::string& source) {
    if (s.volume && s.embedding) s.embedding->requireSize(s.volume->voxelCount());
    s.settings.validate(source, s.volume ? s.volume->dims() : 0);
}

constexpr std::uint64_t kMaxSceneBytes = std::uint64_t(256) << 20; // a scene is a description, not data

Scene loadScene(const std::filesystem::path& file, bool loadData) {
    // A regular, readable file of bounded size: a FIFO would block for ever, a folder or an
    // unreadable file is named with its reason (io::regularFileSize).
    const std::string text = io::readWholeFile(file, kMaxSceneBytes);
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) { // parse_error, and out_of_range for a number no double holds (1e400)
        throw InputError(file.string(), "<syntax>", "valid JSON", e.what());
    }
    Scene s = sceneFromJson(j, file.string());
    s.baseDir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    // Like the data files, a relative index cache folder is the scene folder's (not the working
    // directory's); it is kept resolved, so a saved copy elsewhere still points at the same folder.
    std::string& cache = s.settings.fullData.indexCache;
    if (!cache.empty() && std::filesystem::path(cache).is_relative()) cache = s.resolve(cache).lexically_normal().string();
    if (loadData) {
        try {
            loadSceneData(s);
        } catch (const InputError& e) {
            // A setting that does not fit the data (mip_dimension ≥ D) is the scene's, not the volume's.
            if (e.field().rfind("settings.", 0) != 0 || e.file() == file.string()) throw;
            throw InputError(file.string(), e.field(), e.expected() + " (D of " + e.file() + ")", e.found());
        }
    }
    return s;
}

void saveScene(const Scene& s, const std::filesystem::path& file) {
    io::AtomicFile out(file);
    out.stream() << sceneToJson(s).dump(2) << '\n';
    out.commit();
}

} // namespace mvr
