#pragma once
// "WxH" → (W, H) with 1 ≤ W, H ≤ 16384, the whole text a size ("16x16x" and "16abcx4" are not);
// nullopt otherwise. The CLI's --size and the benchmark's --sizes read sizes with it.
#include <optional>
#include <string>
#include <utility>

namespace mvr {

std::optional<std::pair<int, int>> parseImageSize(const std::string& text);

} // namespace mvr
