#include "bench/FullDataGrid.h"

#include "core/Error.h"
#include "core/SettingsSchema.h"
#include "core/StrictJson.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <sstream>

namespace mvr::bench {

extern const std::string_view kBuiltInGridJson; // FullDataGridJson.cpp (generated)

namespace {
using json = nlohmann::json;

std::string valueText(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
} // namespace

std::vector<GridConfig> parseGrid(const json& grid, const std::string& source, const FullDataParams& run) {
    if (!grid.is_array()) throw InputError(source, "<root>", "an array of configurations", jsonTypeName(grid));
    std::vector<GridConfig> out;
    std::map<std::string, FullDataParams> known = {{"default", FullDataParams::defaults()},
                                                   {"reference", FullDataParams::reference()}};
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const json& row = grid[i];
        const std::string at = "[" + std::to_string(i) + "]";
        if (!row.is_object()) throw InputError(source, at, "a configuration object", jsonTypeName(row));
        StrictObject o(row, at, source); // types and unknown keys, errors naming "[i].key"
        GridConfig c;
        c.name = o.string("name");
        c.group = o.string("group");
        c.from = o.string("from");
        c.note = o.string("note", "");
        const std::string where = at + " (" + c.name + ")";
        if (known.count(c.name) && c.name != "default" && c.name != "reference")
            throw InputError(source, where + ".name", "a name not used before", c.name);
        auto base = known.find(c.from);
        if (base == known.end())
            throw InputError(source, where + ".from", "default, reference or an earlier configuration", c.from);
        RenderSettings s;
        s.fullData = base->second;
        if (o.has("set")) {
            const json& set = o.at("set");
            if (!set.is_object()) throw InputError(source, where + ".set", "an object of settings", jsonTypeName(set));
            for (const auto& [k, v] : set.items()) {
                if (k.rfind("full_data.", 0) != 0)
                    throw InputError(source, where + ".set." + k, "a full_data.* setting", k);
                c.set.emplace_back(k, valueText(v));
                applySettingAssignment(s, k + "=" + valueText(v), source + " " + where);
            }
        }
        o.finish();
        s.fullData.indexCache = run.indexCache;
        s.fullData.threads = run.threads;
        s.fullData.memoryBudgetMB = run.memoryBudgetMB;
        s.validate(source + " " + where);
        c.params = s.fullData;
        known[c.name] = c.params;
        out.push_back(std::move(c));
    }
    return out;
}

std::vector<GridConfig> parseGridFile(const std::string& path, const FullDataParams& run) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, "<file>", "a readable JSON file of configurations", "cannot open");
    json j;
    try {
        j = json::parse(f);
    } catch (const json::exception& e) { // a syntax error, or a number no double holds (1e400)
        throw InputError(path, "<json>", "valid JSON", e.what());
    }
    return parseGrid(j, path, run);
}

std::vector<GridConfig> loadGrid(const std::string& path, const FullDataParams& run) {
    return path.empty() ? builtInGrid(run) : parseGridFile(path, run);
}

std::string_view builtInGridText() { return kBuiltInGridJson; }

std::vector<GridConfig> builtInGrid(const FullDataParams& run) {
    return parseGrid(json::parse(kBuiltInGridJson), "src/bench/full_data_grid.json", run);
}

std::string listGrid(const std::vector<GridConfig>& grid) {
    std::ostringstream o;
    for (const GridConfig& c : grid) {
        o << c.name << "\t" << c.group << "\tfrom " << c.from;
        for (const auto& [k, v] : c.set) o << "  " << k << "=" << v;
        if (!c.note.empty()) o << "  # " << c.note;
        o << "\n";
    }
    return o.str();
}

} // namespace mvr::bench
