#include "core/io/ChannelNames.h"

#include <nlohmann/json.hpp>

namespace mvr::io {

std::vector<std::string> parseChannelNames(std::string_view text, std::int64_t dims) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false); // not ours: no exception
    if (!j.is_object() || !j.contains(kChannelNamesKey) || !j[kChannelNamesKey].is_number_integer() ||
        j[kChannelNamesKey].get<std::int64_t>() != 1 || !j.contains("channels"))
        return {};
    const nlohmann::json& c = j["channels"];
    if (!c.is_array() || std::int64_t(c.size()) != dims) return {};
    std::vector<std::string> names;
    for (const auto& n : c) {
        if (!n.is_string()) return {};
        names.push_back(n.get<std::string>());
    }
    return names;
}

std::string channelNamesJson(const Volume& v) {
    const std::vector<std::string>& names = v.dimensionNames();
    if (names.empty() || std::int64_t(names.size()) != v.dims()) return {};
    return nlohmann::json{{kChannelNamesKey, 1}, {"channels", names}}.dump();
}

} // namespace mvr::io
