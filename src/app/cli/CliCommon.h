#pragma once
// Small parsing helpers shared by the CLI commands.
#include "core/RenderSettings.h"

#include <string>
#include <utility>
#include <vector>

namespace mvr::cli {

// "WxH" → (W, H); throws CLI::ValidationError with the expected form.
std::pair<int, int> parseSize(const std::string& s);
RenderMode parseModeOption(const std::string& s);
double median(std::vector<double> v);

} // namespace mvr::cli
