#include "PlotPng.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mvr::plot {

namespace {

// The classic 5×7 LCD font for ASCII 32–126: five column bytes per glyph, bit 0 = top row.
constexpr std::uint8_t kFont[95][5] = {
    {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5F, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00}, // ' ' ! "
    {0x14, 0x7F, 0x14, 0x7F, 0x14}, {0x24, 0x2A, 0x7F, 0x2A, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62}, // # $ %
    {0x36, 0x49, 0x55, 0x22, 0x50}, {0x00, 0x05, 0x03, 0x00, 0x00}, {0x00, 0x1C, 0x22, 0x41, 0x00}, // & ' (
    {0x00, 0x41, 0x22, 0x1C, 0x00}, {0x08, 0x2A, 0x1C, 0x2A, 0x08}, {0x08, 0x08, 0x3E, 0x08, 0x08}, // ) * +
    {0x00, 0x50, 0x30, 0x00, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00}, // , - .
    {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3E, 0x51, 0x49, 0x45, 0x3E}, {0x00, 0x42, 0x7F, 0x40, 0x00}, // / 0 1
    {0x42, 0x61, 0x51, 0x49, 0x46}, {0x21, 0x41, 0x45, 0x4B, 0x31}, {0x18, 0x14, 0x12, 0x7F, 0x10}, // 2 3 4
    {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3C, 0x4A, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03}, // 5 6 7
    {0x36, 0x49, 0x49, 0x49, 0x36}, {0x06, 0x49, 0x49, 0x29, 0x1E}, {0x00, 0x36, 0x36, 0x00, 0x00}, // 8 9 :
    {0x00, 0x56, 0x36, 0x00, 0x00}, {0x08, 0x14, 0x22, 0x41, 0x00}, {0x14, 0x14, 0x14, 0x14, 0x14}, // ; < =
    {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x51, 0x09, 0x06}, {0x32, 0x49, 0x79, 0x41, 0x3E}, // > ? @
    {0x7E, 0x11, 0x11, 0x11, 0x7E}, {0x7F, 0x49, 0x49, 0x49, 0x36}, {0x3E, 0x41, 0x41, 0x41, 0x22}, // A B C
    {0x7F, 0x41, 0x41, 0x22, 0x1C}, {0x7F, 0x49, 0x49, 0x49, 0x41}, {0x7F, 0x09, 0x09, 0x09, 0x01}, // D E F
    {0x3E, 0x41, 0x49, 0x49, 0x7A}, {0x7F, 0x08, 0x08, 0x08, 0x7F}, {0x00, 0x41, 0x7F, 0x41, 0x00}, // G H I
    {0x20, 0x40, 0x41, 0x3F, 0x01}, {0x7F, 0x08, 0x14, 0x22, 0x41}, {0x7F, 0x40, 0x40, 0x40, 0x40}, // J K L
    {0x7F, 0x02, 0x0C, 0x02, 0x7F}, {0x7F, 0x04, 0x08, 0x10, 0x7F}, {0x3E, 0x41, 0x41, 0x41, 0x3E}, // M N O
    {0x7F, 0x09, 0x09, 0x09, 0x06}, {0x3E, 0x41, 0x51, 0x21, 0x5E}, {0x7F, 0x09, 0x19, 0x29, 0x46}, // P Q R
    {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7F, 0x01, 0x01}, {0x3F, 0x40, 0x40, 0x40, 0x3F}, // S T U
    {0x1F, 0x20, 0x40, 0x20, 0x1F}, {0x3F, 0x40, 0x38, 0x40, 0x3F}, {0x63, 0x14, 0x08, 0x14, 0x63}, // V W X
    {0x07, 0x08, 0x70, 0x08, 0x07}, {0x61, 0x51, 0x49, 0x45, 0x43}, {0x00, 0x7F, 0x41, 0x41, 0x00}, // Y Z [
    {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x7F, 0x00}, {0x04, 0x02, 0x01, 0x02, 0x04}, // \ ] ^
    {0x40, 0x40, 0x40, 0x40, 0x40}, {0x00, 0x01, 0x02, 0x04, 0x00}, {0x20, 0x54, 0x54, 0x54, 0x78}, // _ ` a
    {0x7F, 0x48, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x20}, {0x38, 0x44, 0x44, 0x48, 0x7F}, // b c d
    {0x38, 0x54, 0x54, 0x54, 0x18}, {0x08, 0x7E, 0x09, 0x01, 0x02}, {0x0C, 0x52, 0x52, 0x52, 0x3E}, // e f g
    {0x7F, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7D, 0x40, 0x00}, {0x20, 0x40, 0x44, 0x3D, 0x00}, // h i j
    {0x7F, 0x10, 0x28, 0x44, 0x00}, {0x00, 0x41, 0x7F, 0x40, 0x00}, {0x7C, 0x04, 0x18, 0x04, 0x78}, // k l m
    {0x7C, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0x7C, 0x14, 0x14, 0x14, 0x08}, // n o p
    {0x08, 0x14, 0x14, 0x18, 0x7C}, {0x7C, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x20}, // q r s
    {0x04, 0x3F, 0x44, 0x40, 0x20}, {0x3C, 0x40, 0x40, 0x20, 0x7C}, {0x1C, 0x20, 0x40, 0x20, 0x1C}, // t u v
    {0x3C, 0x40, 0x30, 0x40, 0x3C}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x0C, 0x50, 0x50, 0x50, 0x3C}, // w x y
    {0x44, 0x64, 0x54, 0x4C, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x7F, 0x00, 0x00}, // z { |
    {0x00, 0x41, 0x36, 0x08, 0x00}, {0x08, 0x04, 0x08, 0x10, 0x08},                                 // } ~
};

const Rgb8 kInk{40, 40, 40}, kGrid{225, 225, 225}, kAxis{90, 90, 90}, kReference{200, 30, 30};

// A step of 1, 2 or 5 × 10^k giving about `target` intervals over [0, hi].
double niceStep(double hi, int target) {
    const double raw = hi / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) return m * mag;
    return 10.0 * mag;
}

std::string formatValue(double v, double step) {
    char buf[32];
    std::snprintf(buf, sizeof buf, step >= 1.0 ? "%.0f" : step >= 0.1 ? "%.1f" : "%.2f", v);
    return buf;
}

} // namespace

Canvas::Canvas(int width, int height, Rgb8 background) {
    img_.width = width;
    img_.height = height;
    img_.rgba.resize(std::size_t(width) * std::size_t(height) * 4);
    for (std::size_t i = 0; i < img_.rgba.size(); i += 4) {
        img_.rgba[i] = background.r;
        img_.rgba[i + 1] = background.g;
        img_.rgba[i + 2] = background.b;
        img_.rgba[i + 3] = 255;
    }
}

void Canvas::pixel(int x, int y, Rgb8 c) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    std::uint8_t* p = img_.rgba.data() + 4 * (std::size_t(y) * std::size_t(img_.width) + std::size_t(x));
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    p[3] = 255;
}

void Canvas::fillRect(int x0, int y0, int x1, int y1, Rgb8 c) {
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, img_.width);
    y1 = std::min(y1, img_.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) pixel(x, y, c);
}

void Canvas::strokeRect(int x0, int y0, int x1, int y1, Rgb8 c) {
    line(x0, y0, x1, y0, c);
    line(x1, y0, x1, y1, c);
    line(x1, y1, x0, y1, c);
    line(x0, y1, x0, y0, c);
}

void Canvas::line(int x0, int y0, int x1, int y1, Rgb8 c, int thickness, int dash) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    const bool steep = -dy > dx; // thickness grows across the line's main direction
    int err = dx + dy;
    for (int n = 0;; ++n) {
        if (dash <= 0 || (n / dash) % 2 == 0)
            for (int t = 0; t < std::max(1, thickness); ++t) {
                const int o = t - (thickness - 1) / 2;
                steep ? pixel(x0 + o, y0, c) : pixel(x0, y0 + o, c);
            }
        if (x0 == x1 && y0 == y1) break;
        const int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

int Canvas::textWidth(std::string_view s, int scale) {
    return s.empty() ? 0 : (int(s.size()) * kAdvance - 1) * scale;
}

void Canvas::glyph(int x, int y, char ch, Rgb8 c, int scale, bool vertical) {
    const unsigned char u = static_cast<unsigned char>(ch);
    const std::uint8_t* cols = kFont[(u >= 32 && u <= 126) ? u - 32 : '?' - 32];
    for (int col = 0; col < kGlyphW; ++col)
        for (int row = 0; row < kGlyphH; ++row) {
            if (!((cols[col] >> row) & 1)) continue;
            // Vertical: the glyph's columns run upwards, its rows to the right (90° CCW).
            const int px = vertical ? x + row * scale : x + col * scale;
            const int py = vertical ? y - col * scale : y + row * scale;
            fillRect(px, py, px + scale, py + (vertical ? -scale : scale), c);
        }
}

void Canvas::text(int x, int y, std::string_view s, Rgb8 c, int scale, Align align) {
    const int w = textWidth(s, scale);
    if (align == Align::Centre) x -= w / 2;
    if (align == Align::Right) x -= w;
    for (char ch : s) {
        glyph(x, y, ch, c, scale, false);
        x += kAdvance * scale;
    }
}

void Canvas::textVertical(int cx, int cy, std::string_view s, Rgb8 c, int scale) {
    int y = cy + textWidth(s, scale) / 2;
    const int x = cx - kGlyphH * scale / 2;
    for (char ch : s) {
        glyph(x, y, ch, c, scale, true);
        y -= kAdvance * scale;
    }
}

Rgb8 seriesColour(std::size_t i) {
    static const Rgb8 palette[] = {{0, 114, 178},  {230, 159, 0}, {0, 158, 115}, {204, 121, 167},
                                   {86, 180, 233}, {213, 94, 0},  {240, 228, 66}, {120, 120, 120}};
    return palette[i % (sizeof palette / sizeof palette[0])];
}

void drawBarChart(Canvas& cv, int x, int y, int w, int h, const BarChart& ch) {
    const int titleH = 24, legendH = 10 + 14 * int((ch.series.size() + 3) / 4);
    const int left = x + 60, right = x + w - 10, top = y + titleH + legendH, bottom = y + h - 30;
    cv.text(x + w / 2, y + 6, ch.title, kInk, 2, Align::Centre);

    // Legend, four entries per row.
    for (std::size_t s = 0; s < ch.series.size(); ++s) {
        const int lx = left + int(s % 4) * ((right - left) / 4), ly = y + titleH + 4 + 14 * int(s / 4);
        cv.fillRect(lx, ly, lx + 10, ly + 8, seriesColour(s));
        cv.text(lx + 14, ly, ch.series[s], kInk);
    }

    double hi = std::isfinite(ch.referenceLine) ? ch.referenceLine : 0.0;
    for (const auto& row : ch.values)
        for (double v : row)
            if (std::isfinite(v)) hi = std::max(hi, v);
    if (!(hi > 0.0)) hi = 1.0;
    const double step = niceStep(hi * 1.1, 6);
    const double top_v = std::ceil(hi * 1.12 / step) * step;
    auto yOf = [&](double v) { return bottom - int(std::lround((bottom - top) * v / top_v)); };

    for (double v = 0.0; v <= top_v + 1e-9; v += step) {
        const int yy = yOf(v);
        cv.line(left, yy, right, yy, kGrid);
        cv.line(left - 4, yy, left, yy, kAxis);
        cv.text(left - 7, yy - 3, formatValue(v, step), kInk, 1, Align::Right);
    }
    cv.textVertical(x + 12, (top + bottom) / 2, ch.yLabel, kInk);

    const int groups = std::max<int>(1, int(ch.categories.size()));
    const int series = std::max<int>(1, int(ch.series.size()));
    const double groupW = double(right - left) / groups;
    const double barW = std::max(2.0, groupW * 0.8 / series);
    for (int g = 0; g < int(ch.categories.size()); ++g) {
        const double gx = left + groupW * g + groupW * 0.1;
        for (int s = 0; s < int(ch.values.size()); ++s) {
            if (g >= int(ch.values[std::size_t(s)].size())) continue;
            const double v = ch.values[std::size_t(s)][std::size_t(g)];
            const int bx0 = int(gx + barW * s), bx1 = int(gx + barW * (s + 1)) - 1;
            if (!std::isfinite(v)) { // say so, rather than leave a gap that reads as zero
                cv.text((bx0 + bx1) / 2, bottom - 10, "n/a", kAxis, 1, Align::Centre);
                continue;
            }
            cv.fillRect(bx0, yOf(v), bx1, bottom, seriesColour(std::size_t(s)));
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.2f", v);
            cv.text((bx0 + bx1) / 2, yOf(v) - 10, buf, kInk, 1, Align::Centre);
        }
        cv.text(int(left + groupW * (g + 0.5)), bottom + 8, ch.categories[std::size_t(g)], kInk, 1, Align::Centre);
    }
    if (std::isfinite(ch.referenceLine)) {
        const int yy = yOf(ch.referenceLine);
        cv.line(left, yy, right, yy, kReference, 2, 6);
    }
    cv.line(left, top, left, bottom, kAxis);
    cv.line(left, bottom, right, bottom, kAxis);
}

} // namespace mvr::plot
