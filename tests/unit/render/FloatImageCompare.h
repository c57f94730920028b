#pragma once
// Float-image comparators of the unit and stress tests (GL against the CPU oracle, or two GL
// images).
// A value that is NaN or ±Inf on EITHER side makes its channel differ by +Inf, so the pixel is
// over every threshold (std::max(d, NaN) would silently keep d, and NaN > t is false), and images
// whose sizes differ — from each other or from width × height × 4 — are a reported mismatch
// instead of a read past the end of the shorter one.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace mvr::test {

struct FloatDiff {
    bool sizeMismatch = false;
    std::size_t pixels = 0;    // pixels compared
    std::size_t over = 0;      // pixels with some channel differing by more than the threshold
    std::size_t nonFinite = 0; // pixels with a non-finite value on either side
    double fractionOver = 1.0; // over / pixels (1 on a size mismatch)
    double maxDiff = 0.0;      // largest channel difference (+Inf for a non-finite value, and on a size mismatch)
    std::string worst;         // the pixel with the largest difference, both sides
};

inline double channelDiff(float a, float b) {
    return std::isfinite(a) && std::isfinite(b) ? double(std::abs(a - b)) : std::numeric_limits<double>::infinity();
}

// Compares the pixels (x, y) for which `select` is true (all when it is empty), row 0 = top.
inline FloatDiff compareFloat(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
                              double threshold, const std::function<bool(int, int)>& select = {}) {
    FloatDiff d;
    const std::size_t n = std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0));
    if (a.size() != b.size() || a.size() != 4 * n || n == 0) {
        d.sizeMismatch = true;
        d.maxDiff = std::numeric_limits<double>::infinity();
        std::ostringstream s;
        s << "image sizes differ: " << a.size() << " and " << b.size() << " floats for " << width << "x" << height
          << " RGBA";
        d.worst = s.str();
        return d;
    }
    double worst = -1.0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (select && !select(x, y)) continue;
            const std::size_t i = 4 * (std::size_t(y) * std::size_t(width) + std::size_t(x));
            double m = 0.0;
            bool finite = true;
            for (std::size_t k = 0; k < 4; ++k) {
                finite = finite && std::isfinite(a[i + k]) && std::isfinite(b[i + k]);
                m = std::max(m, channelDiff(a[i + k], b[i + k]));
            }
            ++d.pixels;
            d.over += m > threshold ? 1 : 0;
            d.nonFinite += finite ? 0 : 1;
            if (m > worst) {
                worst = m;
                std::ostringstream s;
                s << "pixel (" << x << ", " << y << ") " << a[i] << " " << a[i + 1] << " " << a[i + 2] << " "
                  << a[i + 3] << " vs " << b[i] << " " << b[i + 1] << " " << b[i + 2] << " " << b[i + 3];
                d.worst = s.str();
            }
        }
    d.maxDiff = std::max(worst, 0.0);
    d.fractionOver = d.pixels ? double(d.over) / double(d.pixels) : 0.0;
    return d;
}

// Mean absolute channel difference; +Inf on a size mismatch or a non-finite value on either side.
inline double meanAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::infinity();
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += channelDiff(a[i], b[i]);
    return s / double(a.size());
}

} // namespace mvr::test
