// `mvr settings [--markdown]` and `mvr modes [--markdown]`: the settings schema and the mode table
// as a person reads them (key, default, range, meaning) or as the Markdown tables of
// docs/scene-format.md (the doc test compares the two).
#include "Commands.h"

#include "core/RenderMode.h"
#include "core/SettingsSchema.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace mvr::cli {

Action addSettingsCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("settings", "List every render setting (the keys of --set and scene JSON)");
    auto markdown = std::make_shared<bool>(false), asJson = std::make_shared<bool>(false);
    cmd->add_flag("--markdown", *markdown, "print the table of docs/scene-format.md");
    cmd->add_flag("--json", *asJson,
                  "print the schema as JSON (datasets-scripts/src/mvr_datasets/settings_schema.json)");
    return [markdown, asJson]() {
        if (*markdown) {
            std::fputs(settingsMarkdownTable().c_str(), stdout);
            return 0;
        }
        if (*asJson) {
            std::fputs((settingsSchemaJson().dump(1) + "\n").c_str(), stdout);
            return 0;
        }
        for (std::string_view g : settingGroups()) {
            std::printf("%.*s\n", int(g.size()), g.data());
            for (const SettingSpec& s : settingsSchema()) {
                if (s.group != g) continue;
                const std::string def = formatSettingValue(s, s.defaultValue());
                std::printf("  %-34.*s %-14s %s\n", int(s.key.size()), s.key.data(), def.c_str(),
                            s.rangeText().c_str());
            }
        }
        std::printf("full_data.preset=default|reference resets the full-data keys first.\n");
        return 0;
    };
}

Action addModesCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("modes", "List the render modes (the mode table)");
    auto markdown = std::make_shared<bool>(false);
    cmd->add_flag("--markdown", *markdown, "print the table of docs/scene-format.md");
    return [markdown]() {
        if (*markdown) {
            std::fputs(modeMarkdownTable().c_str(), stdout);
            return 0;
        }
        for (const ModeInfo& m : modeTable()) {
            const std::string_view f = modeFamilyName(m.family);
            std::printf("%-18.*s %-10.*s %.*s\n", int(m.name.size()), m.name.data(), int(f.size()), f.data(),
                        int(m.label.size()), m.label.data());
        }
        return 0;
    };
}

} // namespace mvr::cli
