#pragma once
// A tiny raster plotter for `mvr bench`: filled rectangles, (dashed) lines and text in a built-in
// 5×7 bitmap font, drawn into an RGBA image and written with io::writePng. It exists so the
// benchmark's chart needs no Python or plotting library on the machines that run it.
#include "core/io/Png.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mvr::plot {

struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;
};

enum class Align { Left, Centre, Right };

class Canvas {
public:
    static constexpr int kGlyphW = 5, kGlyphH = 7, kAdvance = 6; // font cell; one pixel of spacing

    Canvas(int width, int height, Rgb8 background = {255, 255, 255});

    int width() const { return img_.width; }
    int height() const { return img_.height; }

    void pixel(int x, int y, Rgb8 c); // clipped to the canvas
    // Fills [x0, x1) × [y0, y1) (corners in any order).
    void fillRect(int x0, int y0, int x1, int y1, Rgb8 c);
    void strokeRect(int x0, int y0, int x1, int y1, Rgb8 c);
    // Bresenham line, `thickness` pixels wide; dash > 0 draws dash-on/dash-off pixel runs.
    void line(int x0, int y0, int x1, int y1, Rgb8 c, int thickness = 1, int dash = 0);
    // Text whose top edge is at y; ASCII 32–126, other characters draw as '?'. `scale` magnifies.
    void text(int x, int y, std::string_view s, Rgb8 c, int scale = 1, Align align = Align::Left);
    // The same text rotated 90° counter-clockwise (reading bottom to top), centred on (cx, cy).
    void textVertical(int cx, int cy, std::string_view s, Rgb8 c, int scale = 1);
    static int textWidth(std::string_view s, int scale = 1);

    const io::Image8& image() const { return img_; }
    void save(const std::filesystem::path& p) const { io::writePng(p, img_); }

private:
    void glyph(int x, int y, char ch, Rgb8 c, int scale, bool vertical);
    io::Image8 img_;
};

// A grouped bar chart: one group per category on the x axis, one bar per series inside a group.
struct BarChart {
    std::string title, yLabel;
    std::vector<std::string> categories;     // x-axis groups
    std::vector<std::string> series;         // legend entries (bars within a group)
    std::vector<std::vector<double>> values; // values[series][category]; NaN = no bar
    double referenceLine = 1.0;              // dashed horizontal line (NaN = none)
};

// Draws the chart into the rectangle [x, x+w) × [y, y+h) of the canvas: axes with "nice" ticks
// from 0, bars labelled with their value, the dashed reference line, a legend.
void drawBarChart(Canvas& canvas, int x, int y, int w, int h, const BarChart& chart);

// Distinct, colour-blind-friendlier series colours (Okabe–Ito), cycling.
Rgb8 seriesColour(std::size_t i);

} // namespace mvr::plot
