#include "core/Error.h"
#include "core/Scene.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace mvr;
using nlohmann::json;

namespace {

json minimal() {
    return json::parse(R"({"mvr_scene": 1, "volume": {"file": "v.nrrd"}, "embedding": {"file": "e.npy"}})");
}

Scene richScene() {
    Scene s = sceneFromJson(minimal(), "t.json");
    s.name = "rich";
    s.files.mask = "m.npy";
    TfRegion a;
    a.name = "a";
    a.rectMin = {0.1, 0.2};
    a.rectMax = {0.3, 0.45};
    a.color = {0.1f, 0.2f, 0.3f, 0.4f};
    a.gradient.enabled = true;
    a.gradient.type = GradientType::Radial;
    a.gradient.xOffset = -0.25;
    a.gradient.width = 1.7;
    a.gradient.rotationDeg = 33;
    s.tf.addRegion(a);
    TfRegion b;
    b.shape = RegionShape::Polygon;
    b.polygon = {{0.5, 0.5}, {0.9, 0.52}, {0.7, 0.93}, {0.61, 0.7}};
    b.color = {1.f / 3.f, 0.7f, 0.9f, 0.123456789f};
    s.tf.addRegion(b);
    s.tf.setTransition(0, 2, {0.9f, 0.8f, 0.7f, 0.6f});
    s.tf.setTransition(1, 1, {0.2f, 0.1f, 0.05f, 0.025f});
    s.tf.setGlobalAlpha({true, 0.3f});
    Camera c;
    c.eye = {1.5, 2.25, 100.125};
    c.target = {3, 4, 5};
    c.fovYDeg = 30;
    s.camera = c;
    s.settings.mode = RenderMode::MaterialMC;
    s.settings.stepSize = 0.3;
    s.settings.clipMin = {0.1, 0.2, 0.3};
    s.settings.shading = true;
    s.settings.fullData = FullDataParams::reference();
    s.settings.fullData.backend = AnnBackend::FaissIvf;
    s.settings.fullData.nprobe = 7;
    return s;
}

std::string errorOf(const json& j) {
    try {
        sceneFromJson(j, "scene.json");
    } catch (const InputError& e) {
        return e.field() + " | " + e.what();
    }
    return "no error";
}

} // namespace

TEST(SceneJson, MinimalSceneTakesDocumentedDefaults) {
    const Scene s = sceneFromJson(minimal(), "t.json");
    EXPECT_EQ(s.files.volume, "v.nrrd");
    EXPECT_EQ(s.settings, RenderSettings{});
    EXPECT_FALSE(s.camera.has_value());
    EXPECT_EQ(s.tf.regionCount(), 0);
}

TEST(SceneJson, RoundTripIsExact) {
    const Scene s = richScene();
    const json j1 = sceneToJson(s);
    const Scene back = sceneFromJson(j1, "t.json");
    EXPECT_TRUE(back.sameDescription(s));
    EXPECT_EQ(sceneToJson(back), j1);
    // Through text as well (the file path): floats survive the decimal representation.
    const Scene back2 = sceneFromJson(json::parse(j1.dump(2)), "t.json");
    EXPECT_TRUE(back2.sameDescription(s));
    EXPECT_EQ(back2.tf.region(1).color.a, 0.123456789f);
}

TEST(SceneJson, SaveAndLoadThroughFile) {
    const auto dir = std::filesystem::temp_directory_path() / "mvr_scene_json_test";
    std::filesystem::create_directories(dir);
    const Scene s = richScene();
    saveScene(s, dir / "s.json");
    const Scene back = loadScene(dir / "s.json", false);
    EXPECT_TRUE(back.sameDescription(s));
    EXPECT_EQ(back.baseDir, dir);
    EXPECT_EQ(back.resolve("v.nrrd"), dir / "v.nrrd");
    std::filesystem::remove_all(dir);
}

TEST(SceneJson, UnknownKeysAreErrorsNamingTheKeyPath) {
    json j = minimal();
    j["colour"] = 1;
    EXPECT_NE(errorOf(j).find("colour"), std::string::npos);
    j = minimal();
    j["settings"] = {{"step_sise", 0.5}};
    EXPECT_EQ(errorOf(j).rfind("settings.step_sise", 0), 0u) << errorOf(j);
    j = minimal();
    j["settings"] = {{"full_data", {{"eff", 3}}}};
    EXPECT_EQ(errorOf(j).rfind("settings.full_data.eff", 0), 0u) << errorOf(j);
    j = minimal();
    j["transfer_function"] = {{"regions", {{{"shape", "rectangle"}, {"min", {0, 0}}, {"max", {1, 1}}, {"colr", 1}}}}};
    EXPECT_EQ(errorOf(j).rfind("transfer_function.regions[0].colr", 0), 0u) << errorOf(j);
}

TEST(SceneJson, WrongTypesAndRangesNameTheKey) {
    json j = minimal();
    j["settings"] = {{"step_size", "fast"}};
    EXPECT_EQ(errorOf(j).rfind("settings.step_size", 0), 0u);
    j["settings"] = {{"step_size", 0.0}};
    EXPECT_EQ(errorOf(j).rfind("settings.step_size", 0), 0u);
    j["settings"] = {{"mode", "smooth-nn"}}; // the reference's dead mode is not a mode of mvr
    EXPECT_EQ(errorOf(j).rfind("settings.mode", 0), 0u);
    j["settings"] = {{"clip_min", {0.5, 0, 0}}, {"clip_max", {0.4, 1, 1}}};
    EXPECT_EQ(errorOf(j).rfind("settings.clip_min", 0), 0u) << errorOf(j);
    j["settings"] = {{"full_data", {{"k", 0}}}};
    EXPECT_EQ(errorOf(j).rfind("settings.full_data.k", 0), 0u);
    j["settings"] = {{"full_data", {{"k", 2.5}}}};
    EXPECT_EQ(errorOf(j).rfind("settings.full_data.k", 0), 0u);
    j["settings"] = {{"full_data", {{"retire_factor", 1.5}}}};
    EXPECT_EQ(errorOf(j).rfind("settings.full_data.retire_factor", 0), 0u) << errorOf(j);
    j["settings"] = {{"full_data", {{"refine_ef", 0}}}};
    EXPECT_EQ(errorOf(j).rfind("settings.full_data.refine_ef", 0), 0u) << errorOf(j);
    j = minimal();
    j["mvr_scene"] = 2;
    EXPECT_EQ(errorOf(j).rfind("mvr_scene", 0), 0u);
    j = minimal();
    j.erase("embedding");
    EXPECT_EQ(errorOf(j).rfind("embedding", 0), 0u);
    j = minimal();
    j["camera"] = {{"eye", {0, 0, 0}}, {"target", {0, 0, 0}}};
    EXPECT_EQ(errorOf(j).rfind("camera.target", 0), 0u) << errorOf(j);
    j = minimal();
    j["transfer_function"] = {{"regions", {{{"shape", "rectangle"}, {"min", {0, 0}}, {"max", {1, 1}},
                                            {"color", {0, 0, 2, 1}}}}}};
    EXPECT_EQ(errorOf(j).rfind("transfer_function.regions[0].color[2]", 0), 0u) << errorOf(j);
    j["transfer_function"] = {{"regions", {{{"shape", "rectangle"}, {"min", {0, 0}}, {"max", {1, 1}}}}},
                              {"transitions", {{{0, 0, 0, 0}}}}};
    EXPECT_EQ(errorOf(j).rfind("transfer_function.transitions", 0), 0u) << errorOf(j);
    j["transfer_function"] = {{"regions", {{{"shape", "rectangle"}, {"min", {0.5, 0}}, {"max", {0.4, 1}}}}}};
    EXPECT_EQ(errorOf(j).rfind("transfer_function.regions[0].max", 0), 0u) << errorOf(j);
    j["transfer_function"] = {{"regions", {{{"shape", "polygon"}, {"points", {{0, 0}, {1, 1}}}}}}};
    EXPECT_EQ(errorOf(j).rfind("transfer_function.regions[0].points", 0), 0u) << errorOf(j);
}

TEST(SceneJson, FullDataPresetAppliesFirstThenOverrides) {
    json j = minimal();
    j["settings"] = {{"full_data", {{"preset", "reference"}, {"k", 9}}}};
    const Scene s = sceneFromJson(j, "t.json");
    FullDataParams expected = FullDataParams::reference();
    expected.k = 9;
    EXPECT_EQ(s.settings.fullData, expected);
    EXPECT_EQ(s.settings.fullData.efConstruction, 32);
    EXPECT_EQ(s.settings.fullData.ef, 8);
}

TEST(SceneJson, MalformedFileNamesTheFile) {
    const auto p = std::filesystem::temp_directory_path() / "mvr_bad_scene.json";
    {
        std::ofstream(p) << "{\"mvr_scene\": 1, ";
    }
    try {
        loadScene(p, false);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), p.string());
    }
    // A number no double holds is a syntax error of the file too (nlohmann: out_of_range, not parse_error).
    {
        std::ofstream(p) << R"({"mvr_scene": 1, "volume": {"file": "v.nrrd"}, "embedding": {"file": "e.npy"},
                               "settings": {"step_size": 1e400}})";
    }
    try {
        loadScene(p, false);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), p.string());
    }
    std::filesystem::remove(p);
    EXPECT_THROW(loadScene("/nonexistent/x.json", false), InputError);
}

TEST(SceneJson, RelativeIndexCacheIsTheSceneFoldersLikeTheDataFiles) {
    const auto dir = std::filesystem::temp_directory_path() / "mvr_scene_cache_test";
    std::filesystem::create_directories(dir);
    Scene s = richScene();
    s.settings.fullData.indexCache = "cache/ann";
    saveScene(s, dir / "s.json");
    EXPECT_EQ(loadScene(dir / "s.json", false).settings.fullData.indexCache, (dir / "cache" / "ann").string());
    s.settings.fullData.indexCache = "/abs/cache";
    saveScene(s, dir / "s.json");
    EXPECT_EQ(loadScene(dir / "s.json", false).settings.fullData.indexCache, "/abs/cache");
    s.settings.fullData.indexCache.clear(); // empty: the user's cache directory
    saveScene(s, dir / "s.json");
    EXPECT_EQ(loadScene(dir / "s.json", false).settings.fullData.indexCache, "");
    std::filesystem::remove_all(dir);
}
