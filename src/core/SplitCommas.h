#pragma once
// "a,b,,c" → {"a", "b", "c"}: the comma-separated lists of the command-line options.
#include <string>
#include <vector>

namespace mvr {

std::vector<std::string> splitCommas(const std::string& s);

} // namespace mvr
