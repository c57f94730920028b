#pragma once
// The settings schema: every render setting declared once — its key, type, range, unit, label,
// tooltip and group; its default is the member initialiser of RenderSettings / the `default`
// full-data preset, read through the schema. Scene JSON (read, write, validation), the CLI's
// `--set key=value`, the settings panel, the ManiVault actions and the table in
// docs/scene-format.md are all generated from it; which modes read a setting comes from the mode
// table (ModeInfo::settings). docs/architecture.md explains both tables.
#include "core/RenderSettings.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace mvr {

class StrictObject;

enum class SettingType { Bool, Int, Double, Choice, Vec3, Rgba, Path };
std::string_view settingTypeName(SettingType t); // "bool", "int", …

using SettingValue = std::variant<bool, int, double, std::string, glm::dvec3, glm::dvec4>;

struct SettingSpec {
    std::string_view key; // scene-JSON key under "settings"; "full_data.ef" is ef inside full_data
    SettingType type = SettingType::Double;
    double min = 0.0, max = 0.0; // Int, Double and per component of Vec3 / Rgba
    std::string_view unit;       // shown after the range: "voxels"
    std::string_view label;      // a form's row label
    std::string_view tooltip;    // one or two sentences
    std::string_view group;      // the panel's group box / ManiVault group action
    double uiStep = 0.0;         // spin-box step (0: the type's default)
    bool zeroMeansOff = false;   // Int: 0 is valid besides [min, max]
    std::string_view zeroText;   // what a control shows for 0 ("off", "never", "all cores"), if special
    int decimals = 4;            // Double: digits a control shows
    bool belowDims = false;      // Int: also < the volume's D
    std::function<std::vector<std::string>()> choices;                   // Choice
    std::function<SettingValue(const RenderSettings&)> get;              // the value in a settings object
    std::function<void(RenderSettings&, const SettingValue&)> set;       // writes a value of the right type
    // Besides the mode (the mode table's ModeInfo::reads), whether the setting acts given the
    // others (M only for the graph backends, mst_slack only with the MST filter, …); empty = always.
    std::function<bool(const RenderSettings&)> actsWhen;

    bool fullData() const { return key.substr(0, 10) == "full_data."; }
    std::string_view jsonKey() const { return fullData() ? key.substr(10) : key; } // within its object
    // "[0.01, 5] voxels", "0 (off) or [2, 4]", "hnsw | faiss-ivf | …", "true | false".
    std::string rangeText() const;
    // The default (RenderSettings{}'s value).
    SettingValue defaultValue() const;
    // Modes that read the setting (mode table); empty vector = every mode.
    std::vector<std::string_view> modes() const;
    // Whether the setting changes anything in `s` (its mode reads it and actsWhen holds): hosts
    // enable a control exactly then.
    bool acts(const RenderSettings& s) const;
};

// Every setting, in the order panels and docs show them.
std::span<const SettingSpec> settingsSchema();
const SettingSpec* findSetting(std::string_view key);
// Distinct groups in schema order.
std::vector<std::string_view> settingGroups();

// A value as text ("0.5", "true", "[0, 0, 0]", "embedded") and back. parseSettingValue returns
// nullopt with *why set when the text is not a value of the setting's type or is out of range.
std::string formatSettingValue(const SettingSpec& s, const SettingValue& v);
std::optional<SettingValue> parseSettingValue(const SettingSpec& s, std::string_view text, std::string* why);

// Throws InputError(source, "settings.<key>", expected, found) when `v` is outside the spec's range
// (dims = the volume's D when known, else 0).
void checkSettingValue(const SettingSpec& s, const SettingValue& v, const std::string& source, int dims = 0);

// Scene JSON: the "settings" object (full_data nested, its `preset` applied first).
nlohmann::json settingsToJson(const RenderSettings& s);
RenderSettings settingsFromJson(StrictObject o);

// `--set key=value`: applies one assignment; `full_data.preset=default|reference` resets the
// full-data parameters to a preset first. Throws InputError naming `source` and the key.
void applySettingAssignment(RenderSettings& s, std::string_view assignment, const std::string& source);

// The Markdown table of docs/scene-format.md (key, type, default, range, modes, meaning).
std::string settingsMarkdownTable();
// The schema and the mode names as JSON for other languages (datasets-scripts validates scenes
// with it): {"modes": [names], "settings": [{key, type, min, max, choices, default, …}]}.
nlohmann::json settingsSchemaJson();

} // namespace mvr
