#include "Tolerance.h"

#include "core/Error.h"
#include "core/StrictJson.h"

#include <cstdio>
#include <fstream>

namespace mvr::test {

namespace {
Tolerance fromObject(StrictObject o, std::string name) {
    Tolerance t;
    t.name = std::move(name);
    t.threshold = o.number("threshold", 0.0, 255.0);
    t.maxFraction = o.number("max_fraction", 0.0, 1.0);
    t.maxDiff = o.number("max_diff", 0.0, 255.0, t.maxDiff);
    t.minSsim = o.number("min_ssim", -1.0, 1.0, t.minSsim);
    (void)o.string("description", "");
    o.finish();
    return t;
}
} // namespace

TolerancePresets loadTolerancePresets(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string(), "", "a readable tolerance preset file");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(file.string(), "<syntax>", "valid JSON", e.what());
    }
    if (!j.is_object()) throw InputError(file.string(), "", "an object of presets", jsonTypeName(j));
    TolerancePresets presets;
    StrictObject root(j, "", file.string());
    for (const auto& [name, value] : j.items()) {
        (void)value;
        presets[name] = fromObject(root.object(name), name);
    }
    root.finish();
    return presets;
}

Tolerance toleranceFromJson(const nlohmann::json& v, const TolerancePresets& presets, const std::string& keyPath,
                            const std::string& source) {
    if (v.is_string()) {
        const std::string name = v.get<std::string>();
        const auto it = presets.find(name);
        if (it == presets.end()) {
            std::string names;
            for (const auto& [n, t] : presets) names += (names.empty() ? "" : "|") + n;
            throw InputError(source, keyPath, "a tolerance preset (" + names + ") or an inline object", "\"" + name + "\"");
        }
        return it->second;
    }
    if (v.is_object()) return fromObject(StrictObject(v, keyPath, source), "inline");
    throw InputError(source, keyPath, "a preset name or {threshold, max_fraction}", jsonTypeName(v));
}

bool passes(const CompareStats& s, const Tolerance& t) {
    if (s.sizeMismatch || s.nonFinite > 0 || s.outOfRange > 0) return false;
    return s.fractionOver <= t.maxFraction && s.maxDiff <= t.maxDiff && s.ssim >= t.minSsim;
}

std::string describe(const Tolerance& t) {
    char buf[200];
    if (t.threshold == 0.0 && t.maxFraction == 0.0)
        std::snprintf(buf, sizeof buf, "%s (identical)", t.name.c_str());
    else
        std::snprintf(buf, sizeof buf, "%s (<= %g/255 on >= %g%% of pixels)", t.name.c_str(), t.threshold,
                      100.0 * (1.0 - t.maxFraction));
    std::string out = buf;
    if (t.maxDiff < 255.0) out += ", max diff <= " + std::to_string(int(t.maxDiff));
    if (t.minSsim > -1.0) out += ", SSIM >= " + std::to_string(t.minSsim);
    return out;
}

} // namespace mvr::test
