#include "CliCommon.h"

#include <CLI/CLI.hpp>

#include <algorithm>

namespace mvr::cli {

std::pair<int, int> parseSize(const std::string& s) {
    const auto x = s.find('x');
    try {
        if (x == std::string::npos) throw std::invalid_argument(s);
        std::size_t a = 0, b = 0;
        const int w = std::stoi(s.substr(0, x), &a), h = std::stoi(s.substr(x + 1), &b);
        if (a != x || b != s.size() - x - 1 || w < 1 || h < 1 || w > 16384 || h > 16384) throw std::invalid_argument(s);
        return {w, h};
    } catch (const std::logic_error&) {
        throw CLI::ValidationError("--size", "expected WxH with 1 ≤ W, H ≤ 16384, got '" + s + "'");
    }
}

RenderMode parseModeOption(const std::string& s) {
    auto m = parseRenderMode(s);
    if (!m) throw CLI::ValidationError("--mode", "expected one of " + renderModeChoices() + ", got '" + s + "'");
    return *m;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace mvr::cli
