#pragma once
// The configurations `mvr bench-full` measures, as data: a JSON array of
//   {"name": "S ef16", "group": "hnsw", "from": "+tight d0.3 e0.1", "set": {"full_data.ef": 16},
//    "note": "why the row is there (optional)"}
// where `from` is a preset ("default", "reference") or an earlier configuration and `set` holds
// settings-schema keys under full_data (checked like `--set`: type and range). The built-in grid is
// src/bench/full_data_grid.json; `mvr bench-full --grid FILE` reads another, `--list-configs`
// prints it. Rows vary one thing at a time from a base, so each row's effect is readable.
#include "core/RenderSettings.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mvr::bench {

struct GridConfig {
    std::string name, group, from, note;
    std::vector<std::pair<std::string, std::string>> set; // key, value as `--set` text
    FullDataParams params;                               // the result
};

// Parses a grid. `run` gives what belongs to the run, not to a configuration: the index cache
// folder, the thread count and the memory budget replace those of every row. Throws InputError
// naming `source`, the row and the key (an unknown `from`, a duplicate name, a bad key or value).
std::vector<GridConfig> parseGrid(const nlohmann::json& grid, const std::string& source, const FullDataParams& run);
std::vector<GridConfig> parseGridFile(const std::string& path, const FullDataParams& run);
// The built-in grid.
std::vector<GridConfig> builtInGrid(const FullDataParams& run);
// The grid of `path`, or the built-in one when `path` is empty (`mvr bench-full --grid`).
std::vector<GridConfig> loadGrid(const std::string& path, const FullDataParams& run);
std::string_view builtInGridText();

// One line per configuration: name, group, from and its assignments.
std::string listGrid(const std::vector<GridConfig>& grid);

} // namespace mvr::bench
