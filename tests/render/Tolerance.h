#pragma once
// How close a rendered image must be to its reference. Presets live in tests/render/tolerances.json
// so a case names one ("default") instead of repeating numbers; a case may also give one inline.
#include "ImageCompare.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>

namespace mvr::test {

struct Tolerance {
    std::string name = "inline";
    double threshold = 2.0;    // 8-bit levels: a pixel is "over" when some channel differs by more
    double maxFraction = 0.0;  // largest allowed fraction of pixels over the threshold
    double maxDiff = 255.0;    // optional hard cap on any channel difference (levels)
    double minSsim = -1.0;     // optional lower bound on the luminance SSIM (−1 = not checked)
};

using TolerancePresets = std::map<std::string, Tolerance, std::less<>>;

// Reads {"<name>": {"threshold": levels, "max_fraction": f, "max_diff"?: levels, "min_ssim"?: s,
// "description"?: text}, …}; throws InputError naming the key.
TolerancePresets loadTolerancePresets(const std::filesystem::path& file);

// A case's `tolerance` value: a preset name (string) or an inline object with the preset keys.
Tolerance toleranceFromJson(const nlohmann::json& v, const TolerancePresets& presets, const std::string& keyPath,
                            const std::string& source);

// False for a size mismatch or any invalid value (non-finite / outside [0, 1]) in the rendered
// image, whatever the tolerance; otherwise the fraction, max-diff and SSIM rules.
bool passes(const CompareStats& s, const Tolerance& t);
// "default (≤ 2/255 on ≥ 99.9 % of pixels)".
std::string describe(const Tolerance& t);

} // namespace mvr::test
