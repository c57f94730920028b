// The settings schema and the mode table: every declared setting round-trips through scene JSON and
// `--set`, every range is enforced at both ends, the docs' tables are the generated ones, and the
// mode table's setting keys exist in the schema.
#include "core/Error.h"
#include "core/RenderMode.h"
#include "core/SettingsSchema.h"
#include "core/StrictJson.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

using namespace mvr;

namespace {

// A valid value of the spec's type that differs from `v`.
SettingValue otherValue(const SettingSpec& s, const SettingValue& v) {
    switch (s.type) {
    case SettingType::Bool: return !std::get<bool>(v);
    case SettingType::Int: {
        const int i = std::get<int>(v);
        if (s.zeroMeansOff && i == 0) return int(s.min);
        return i == int(s.min) ? int(s.min) + 1 : int(s.min);
    }
    case SettingType::Double: {
        const double d = std::get<double>(v);
        return d == s.max ? (s.min + s.max) / 2 : s.max;
    }
    case SettingType::Choice: {
        for (const std::string& c : s.choices())
            if (c != std::get<std::string>(v)) return c;
        return v;
    }
    case SettingType::Path: return std::string("some/cache");
    case SettingType::Vec3: {
        glm::dvec3 x = std::get<glm::dvec3>(v);
        x.y = x.y == s.max ? s.min : s.max; // clip boxes stay valid: only y moves, min ≤ max kept below
        return x;
    }
    case SettingType::Rgba: {
        glm::dvec4 x = std::get<glm::dvec4>(v);
        x.g = x.g == 0.25 ? 0.75 : 0.25;
        return x;
    }
    }
    return v;
}

std::string readFile(const std::string& path) {
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// The text between `<!-- NAME:begin -->` and `<!-- NAME:end -->` (without the marker lines).
std::string section(const std::string& doc, const std::string& name) {
    const std::string b = "<!-- " + name + ":begin -->\n", e = "<!-- " + name + ":end -->";
    const std::size_t i = doc.find(b), j = doc.find(e);
    if (i == std::string::npos || j == std::string::npos || j < i) return "<no " + name + " section>";
    return doc.substr(i + b.size(), j - i - b.size());
}

RenderSettings fromJson(const nlohmann::json& j) { return settingsFromJson(StrictObject(j, "settings", "test.json")); }

} // namespace

TEST(SettingsSchema, KeysAreUniqueAndEveryAccessorWritesItsOwnMember) {
    std::set<std::string_view> keys;
    for (const SettingSpec& s : settingsSchema()) {
        EXPECT_TRUE(keys.insert(s.key).second) << s.key;
        EXPECT_FALSE(s.label.empty()) << s.key;
        EXPECT_FALSE(s.tooltip.empty()) << s.key;
        EXPECT_FALSE(s.group.empty()) << s.key;
        RenderSettings r;
        const SettingValue before = s.get(r);
        const SettingValue after = otherValue(s, before);
        ASSERT_NE(before, after) << s.key;
        s.set(r, after);
        EXPECT_EQ(s.get(r), after) << s.key;
        // Only this setting changed.
        for (const SettingSpec& o : settingsSchema())
            if (o.key != s.key) {
                EXPECT_EQ(o.get(r), o.get(RenderSettings{})) << s.key << " changed " << o.key;
            }
    }
    EXPECT_EQ(keys.size(), settingsSchema().size());
}

TEST(SettingsSchema, EverySettingRoundTripsThroughSceneJson) {
    for (const SettingSpec& s : settingsSchema()) {
        RenderSettings r;
        s.set(r, otherValue(s, s.get(r)));
        const nlohmann::json j = settingsToJson(r);
        const RenderSettings back = fromJson(j);
        EXPECT_EQ(back, r) << s.key << ": " << j.dump();
    }
    // Every schema key is written, nothing else (besides the full_data object).
    const nlohmann::json j = settingsToJson(RenderSettings{});
    std::size_t written = j.size() - 1 + j.at("full_data").size();
    EXPECT_EQ(written, settingsSchema().size());
}

TEST(SettingsSchema, RangesAreEnforcedAtBothEndsByJsonAndValidate) {
    int checked = 0;
    for (const SettingSpec& s : settingsSchema()) {
        if (s.type != SettingType::Int && s.type != SettingType::Double) continue;
        const double eps = s.type == SettingType::Int ? 1.0 : 1e-9 * std::max(1.0, std::abs(s.max));
        for (double bad : {s.min - eps, s.max + eps}) {
            if (s.zeroMeansOff && bad == 0.0) continue;
            if (s.type == SettingType::Int && (bad < -2147483647.0 || bad > 2147483647.0)) continue;
            RenderSettings r;
            s.set(r, s.type == SettingType::Int ? SettingValue(int(bad)) : SettingValue(bad));
            EXPECT_THROW(r.validate("test"), InputError) << s.key << " = " << bad;
            nlohmann::json j = settingsToJson(r);
            try {
                fromJson(j);
                ADD_FAILURE() << s.key << " = " << bad << " was read";
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find(std::string(s.key)), std::string::npos) << e.what();
            }
            ++checked;
        }
        for (double good : {s.min, s.max}) {
            RenderSettings r;
            s.set(r, s.type == SettingType::Int ? SettingValue(int(good)) : SettingValue(good));
            EXPECT_NO_THROW(r.validate("test")) << s.key << " = " << good;
        }
    }
    EXPECT_GT(checked, 40);
    RenderSettings r;
    r.fullData.fieldFactor = 1; // neither off nor a factor
    EXPECT_THROW(r.validate("test"), InputError);
    r.fullData.fieldFactor = 0;
    EXPECT_NO_THROW(r.validate("test"));
    r.mipDimension = 3;
    EXPECT_THROW(r.validate("test", 3), InputError);
    EXPECT_NO_THROW(r.validate("test", 4));
}

TEST(SettingsSchema, AssignmentsParseTypesAndNameWhatIsWrong) {
    RenderSettings r;
    applySettingAssignment(r, "step_size=0.25", "--set");
    applySettingAssignment(r, "shading=on", "--set");
    applySettingAssignment(r, "mode=material-mc", "--set");
    applySettingAssignment(r, "clip_min=0.1,0.2,0.3", "--set");
    applySettingAssignment(r, "background=[1, 1, 1, 0.5]", "--set");
    applySettingAssignment(r, "full_data.ef=64", "--set");
    applySettingAssignment(r, "full_data.backend=faiss-flat", "--set");
    EXPECT_EQ(r.stepSize, 0.25);
    EXPECT_TRUE(r.shading);
    EXPECT_EQ(r.mode, RenderMode::MaterialMC);
    EXPECT_EQ(r.clipMin, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(r.background, glm::dvec4(1, 1, 1, 0.5));
    EXPECT_EQ(r.fullData.ef, 64);
    EXPECT_EQ(r.fullData.backend, AnnBackend::FaissFlat);
    applySettingAssignment(r, "full_data.preset=reference", "--set");
    EXPECT_EQ(r.fullData, FullDataParams::reference());

    auto message = [&](const char* a) {
        RenderSettings x;
        try {
            applySettingAssignment(x, a, "--set");
        } catch (const InputError& e) {
            EXPECT_EQ(x, RenderSettings{}) << a << " changed the settings";
            return std::string(e.what());
        }
        return std::string("<accepted>");
    };
    EXPECT_NE(message("step_size=9").find("settings.step_size"), std::string::npos);
    EXPECT_NE(message("step_size=fast").find("a number"), std::string::npos);
    EXPECT_NE(message("stepsize=0.5").find("step_size"), std::string::npos); // the keys are listed
    EXPECT_NE(message("mode=smooth").find("material-mc"), std::string::npos);
    EXPECT_NE(message("clip_min=0.1,0.2").find("three numbers"), std::string::npos);
    EXPECT_NE(message("full_data.k=0").find("settings.full_data.k"), std::string::npos);
    EXPECT_NE(message("shading").find("key=value"), std::string::npos);
    EXPECT_NE(message("full_data.field_factor=1").find("0 (off)"), std::string::npos);
}

TEST(SettingsSchema, ModesOfASettingComeFromTheModeTable) {
    const SettingSpec* mip = findSetting("mip_dimension");
    ASSERT_NE(mip, nullptr);
    EXPECT_EQ(mip->modes(), std::vector<std::string_view>{"mip"});
    EXPECT_TRUE(findSetting("step_size")->modes().empty()); // every mode
    const std::vector<std::string_view> ef = findSetting("full_data.ef")->modes();
    EXPECT_EQ(ef, (std::vector<std::string_view>{"full", "material-full"}));
    // Every key a mode row names is a schema key or the prefix of some.
    for (const ModeInfo& m : modeTable())
        for (std::string_view k : m.settings) {
            bool found = false;
            for (const SettingSpec& s : settingsSchema())
                found = found || s.key == k || s.key.substr(0, k.size() + 1) == std::string(k) + ".";
            EXPECT_TRUE(found) << m.name << " reads unknown setting " << k;
        }
}

TEST(ModeTable, NamesAreUniqueAndParse) {
    std::set<std::string_view> names;
    std::set<int> values;
    for (const ModeInfo& m : modeTable()) {
        EXPECT_TRUE(names.insert(m.name).second) << m.name;
        EXPECT_TRUE(values.insert(int(m.mode)).second) << m.name;
        EXPECT_EQ(parseRenderMode(m.name), m.mode);
        EXPECT_FALSE(m.label.empty());
        EXPECT_FALSE(m.help.empty());
        EXPECT_NE(m.resources, 0u) << m.name;
    }
    EXPECT_FALSE(parseRenderMode("smooth-nn")); // the reference's dead mode is not a mode of mvr
    EXPECT_EQ(renderModeList(ModeFamily::TwoStep), "material-nn, material-mc, material-surfacenets, material-embedded");
    EXPECT_THROW(registerMode({RenderMode::NN, "again", "x", "x", ModeFamily::Basic, kColorTf, false, false, {}}),
                 std::invalid_argument);
}

TEST(ModeTable, ARegisteredModeIsAValidSceneMode) {
    registerMode({RenderMode(90), "trial-json", "trial", "A mode only this test knows.", ModeFamily::Basic, kColorTf,
                  false, false, {}});
    nlohmann::json j = {{"mode", "trial-json"}};
    EXPECT_EQ(fromJson(j).mode, RenderMode(90));
    EXPECT_NE(renderModeChoices().find("trial-json"), std::string::npos);
    unregisterMode(RenderMode(90));
    EXPECT_THROW(fromJson(j), InputError);
}

// docs/scene-format.md shows the tables the code generates (`mvr settings --markdown`,
// `mvr modes --markdown`); this fails when one changed without the other.
TEST(SettingsSchema, DocTablesAreTheGeneratedOnes) {
    const std::string doc = readFile(MVR_SOURCE_DIR "/docs/scene-format.md");
    EXPECT_EQ(section(doc, "settings-table"), settingsMarkdownTable())
        << "regenerate with: mvr settings --markdown";
    EXPECT_EQ(section(doc, "modes-table"), modeMarkdownTable()) << "regenerate with: mvr modes --markdown";
}

// datasets-scripts validates scenes with the schema exported as JSON; the committed copy must be
// what the code generates.
TEST(SettingsSchema, ThePythonCopyOfTheSchemaIsTheGeneratedOne) {
    const std::string path = MVR_SOURCE_DIR "/datasets-scripts/src/mvr_datasets/settings_schema.json";
    const std::string text = readFile(path);
    ASSERT_FALSE(text.empty()) << path;
    EXPECT_EQ(nlohmann::json::parse(text), settingsSchemaJson())
        << "regenerate with: mvr settings --json > " << path;
}
