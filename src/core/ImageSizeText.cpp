#include "core/ImageSizeText.h"

#include <stdexcept>

namespace mvr {

std::optional<std::pair<int, int>> parseImageSize(const std::string& s) {
    const auto x = s.find('x');
    if (x == std::string::npos) return std::nullopt;
    try {
        std::size_t a = 0, b = 0;
        const int w = std::stoi(s.substr(0, x), &a), h = std::stoi(s.substr(x + 1), &b);
        if (a != x || b != s.size() - x - 1 || w < 1 || h < 1 || w > 16384 || h > 16384) return std::nullopt;
        return std::make_pair(w, h);
    } catch (const std::logic_error&) {
        return std::nullopt;
    }
}

} // namespace mvr
