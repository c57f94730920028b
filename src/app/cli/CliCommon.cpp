#include "CliCommon.h"

#include "core/Phantom.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>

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

std::vector<std::string> splitCommas(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

Scene phantomSceneOption(const std::string& spec) {
    const std::vector<std::string> parts = splitCommas(spec);
    PhantomParams p;
    try {
        if (parts.empty() || parts.size() > 2) throw std::invalid_argument(spec);
        // The whole text must be the number ("16abc" is not 16).
        auto whole = [](const std::string& t) {
            std::size_t used = 0;
            const int v = std::stoi(t, &used);
            if (used != t.size()) throw std::invalid_argument(t);
            return v;
        };
        p.size = whole(parts[0]);
        if (parts.size() == 2) p.dims = whole(parts[1]);
        if (p.size < 2 || p.size > 1024 || p.dims < 1 || p.dims > 4096) throw std::invalid_argument(spec);
    } catch (const std::logic_error&) {
        throw CLI::ValidationError("--phantom", "expected N or N,D (2 ≤ N ≤ 1024, 1 ≤ D ≤ 4096), got '" + spec + "'");
    }
    std::printf("generating the phantom %d³ × %d ...\n", p.size, p.dims);
    std::fflush(stdout);
    return makePhantomScene(makePhantom(p));
}

} // namespace mvr::cli
