#pragma once
// Small parsing helpers shared by the CLI commands.
#include "core/RenderSettings.h"
#include "core/Scene.h"

#include <string>
#include <utility>
#include <vector>

namespace mvr::cli {

// "WxH" → (W, H); throws CLI::ValidationError with the expected form.
std::pair<int, int> parseSize(const std::string& s);
RenderMode parseModeOption(const std::string& s);
double median(std::vector<double> v);
// "a,b,,c" → {"a", "b", "c"}.
std::vector<std::string> splitCommas(const std::string& s);
// --phantom N[,D]: generates the phantom (core/Phantom) as an in-memory scene, with the camera
// `mvr phantom` writes; throws CLI::ValidationError for a bad spec.
Scene phantomSceneOption(const std::string& spec);

} // namespace mvr::cli
