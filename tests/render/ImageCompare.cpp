#include "ImageCompare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mvr::test {

LevelImage levels(const io::Image8& img) {
    LevelImage l{img.width, img.height, std::vector<double>(img.rgba.begin(), img.rgba.end())};
    return l;
}

namespace {
float clamp01(float v) { return std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f; }
// |a − b|, or +Inf when either side is NaN/±Inf (NaN would compare false with every threshold).
double channelDiff(double a, double b) {
    return std::isfinite(a) && std::isfinite(b) ? std::abs(a - b) : std::numeric_limits<double>::infinity();
}
} // namespace

LevelImage levels(const std::vector<float>& rgba, int width, int height) {
    LevelImage l{width, height, std::vector<double>(rgba.size())};
    for (std::size_t i = 0; i < rgba.size(); ++i) l.rgba[i] = double(rgba[i]) * 255.0;
    return l;
}

ValueCounts countInvalid(const std::vector<float>& rgba) {
    ValueCounts c;
    for (std::size_t i = 0; i < rgba.size(); ++i) {
        const float v = rgba[i];
        const bool nonFinite = !std::isfinite(v), outOfRange = !nonFinite && (v < 0.f || v > 1.f);
        c.nonFinite += nonFinite ? 1 : 0;
        c.outOfRange += outOfRange ? 1 : 0;
        if ((nonFinite || outOfRange) && c.first < 0) c.first = std::int64_t(i);
    }
    return c;
}

void addInvalid(CompareStats& s, const ValueCounts& c) {
    s.nonFinite += c.nonFinite;
    s.outOfRange += c.outOfRange;
}

io::Image8 toImage8(const std::vector<float>& rgba, int width, int height) {
    io::Image8 img{width, height, std::vector<std::uint8_t>(rgba.size())};
    for (std::size_t i = 0; i < rgba.size(); ++i) img.rgba[i] = std::uint8_t(std::lround(clamp01(rgba[i]) * 255.f));
    return img;
}

CompareStats compare(const LevelImage& a, const LevelImage& b, double threshold) {
    CompareStats s;
    if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) {
        s.sizeMismatch = true;
        s.maxDiff = 255.0;
        s.fractionOver = 1.0;
        s.ssim = 0.0;
        return s;
    }
    for (double v : a.rgba) {
        if (!std::isfinite(v))
            ++s.nonFinite;
        else if (v < 0.0 || v > 255.0)
            ++s.outOfRange;
    }
    const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
    for (std::size_t p = 0; p < pixels; ++p) {
        bool over = false;
        for (int c = 0; c < 4; ++c) {
            const double d = channelDiff(a.rgba[4 * p + std::size_t(c)], b.rgba[4 * p + std::size_t(c)]);
            s.maxDiffPerChannel[std::size_t(c)] = std::max(s.maxDiffPerChannel[std::size_t(c)], d);
            if (d > s.maxDiff) {
                s.maxDiff = d;
                s.worstX = int(p % std::size_t(a.width));
                s.worstY = int(p / std::size_t(a.width));
            }
            over = over || d > threshold;
        }
        s.pixelsOver += over ? 1 : 0;
    }
    s.fractionOver = pixels ? double(s.pixelsOver) / double(pixels) : 0.0;
    s.ssim = ssimLuminance(a, b);
    return s;
}

double ssimLuminance(const LevelImage& a, const LevelImage& b) {
    if (a.width != b.width || a.height != b.height || a.width < 1 || a.height < 1) return 0.0;
    const int w = a.width, h = a.height;
    auto luma = [](const LevelImage& im, std::size_t p) {
        return 0.299 * im.rgba[4 * p] + 0.587 * im.rgba[4 * p + 1] + 0.114 * im.rgba[4 * p + 2];
    };
    // Summed-area tables of x, y, x², y², x·y: every window's moments in O(1).
    const std::size_t W1 = std::size_t(w) + 1;
    std::array<std::vector<double>, 5> sat;
    for (auto& t : sat) t.assign(W1 * (std::size_t(h) + 1), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * std::size_t(w) + std::size_t(x);
            const double X = luma(a, p), Y = luma(b, p);
            const double v[5] = {X, Y, X * X, Y * Y, X * Y};
            const std::size_t i = (std::size_t(y) + 1) * W1 + std::size_t(x) + 1;
            for (int k = 0; k < 5; ++k)
                sat[std::size_t(k)][i] = v[k] + sat[std::size_t(k)][i - 1] + sat[std::size_t(k)][i - W1] -
                                         sat[std::size_t(k)][i - W1 - 1];
        }
    const int wx = std::min(8, w), wy = std::min(8, h);
    const double n = double(wx) * double(wy);
    const double C1 = (0.01 * 255) * (0.01 * 255), C2 = (0.03 * 255) * (0.03 * 255);
    double sum = 0.0;
    std::int64_t count = 0;
    for (int y = 0; y + wy <= h; ++y)
        for (int x = 0; x + wx <= w; ++x) {
            double m[5];
            const std::size_t i00 = std::size_t(y) * W1 + std::size_t(x), i01 = i00 + std::size_t(wx);
            const std::size_t i10 = i00 + std::size_t(wy) * W1, i11 = i10 + std::size_t(wx);
            for (int k = 0; k < 5; ++k) {
                const auto& t = sat[std::size_t(k)];
                m[k] = (t[i11] - t[i01] - t[i10] + t[i00]) / n;
            }
            // Population (co)variances of the window; tiny negative values from cancellation → 0.
            const double vx = std::max(0.0, m[2] - m[0] * m[0]), vy = std::max(0.0, m[3] - m[1] * m[1]);
            const double cxy = m[4] - m[0] * m[1];
            sum += ((2 * m[0] * m[1] + C1) * (2 * cxy + C2)) / ((m[0] * m[0] + m[1] * m[1] + C1) * (vx + vy + C2));
            ++count;
        }
    return count ? sum / double(count) : 1.0;
}

io::Image8 diffImage(const LevelImage& a, const LevelImage& b, double gain) {
    io::Image8 out{a.width, a.height, std::vector<std::uint8_t>(std::size_t(a.width) * std::size_t(a.height) * 4, 255)};
    if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size()) {
        for (std::size_t p = 0; p < out.rgba.size(); p += 4) out.rgba[p + 1] = 0; // magenta
        return out;
    }
    // ceil: a sub-level float difference still shows as one amplified level; non-finite → 255.
    auto shown = [gain](double d) {
        return std::isfinite(d) ? std::clamp(std::ceil(d - 1e-9) * gain, 0.0, 255.0) : 255.0;
    };
    for (std::size_t p = 0; p < out.rgba.size(); p += 4) {
        const double alpha = shown(channelDiff(a.rgba[p + 3], b.rgba[p + 3]));
        for (std::size_t c = 0; c < 3; ++c)
            out.rgba[p + c] = std::uint8_t(std::max(shown(channelDiff(a.rgba[p + c], b.rgba[p + c])), alpha));
    }
    return out;
}

std::string describe(const CompareStats& s, double threshold) {
    if (s.sizeMismatch) return "image sizes differ";
    std::string invalid;
    if (s.nonFinite || s.outOfRange)
        invalid = std::to_string(s.nonFinite) + " non-finite and " + std::to_string(s.outOfRange) +
                  " out-of-[0,1] values in the rendered float image; ";
    char buf[256];
    if (s.maxDiff == 0.0) return invalid + "identical";
    std::snprintf(buf, sizeof buf,
                  "%.4f%% of pixels over %g/255 (%lld px), max diff %.3g/255 at (%d, %d) [R %.3g G %.3g B %.3g A %.3g], "
                  "SSIM %.5f",
                  100.0 * s.fractionOver, threshold, static_cast<long long>(s.pixelsOver), s.maxDiff, s.worstX,
                  s.worstY, s.maxDiffPerChannel[0], s.maxDiffPerChannel[1], s.maxDiffPerChannel[2],
                  s.maxDiffPerChannel[3], s.ssim);
    return invalid + buf;
}

} // namespace mvr::test
