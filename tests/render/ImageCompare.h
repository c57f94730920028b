#pragma once
// Image comparison for the render regression harness: per-channel absolute differences in 8-bit
// levels, the fraction of pixels over a threshold, and SSIM on luminance. Works on 8-bit images
// (reference PNGs) and on straight-RGBA float images (Renderer::readFloat vs the CPU oracle),
// so the oracle is judged without an extra rounding step.
#include "core/io/Png.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mvr::test {

// An image in 8-bit levels as doubles, row 0 = top, RGBA interleaved. Both inputs of a comparison
// are converted to this, so one code path serves 8-bit and float images.
struct LevelImage {
    int width = 0, height = 0;
    std::vector<double> rgba; // width·height·4, in [0, 255]
};
LevelImage levels(const io::Image8& img);
// Floats are clamped to [0, 1] like Renderer::readImage (non-finite → 0) and scaled by 255, not rounded.
LevelImage levels(const std::vector<float>& rgba, int width, int height);
// Rounded and clamped like Renderer::readImage.
io::Image8 toImage8(const std::vector<float>& rgba, int width, int height);

struct CompareStats {
    bool sizeMismatch = false;
    double maxDiff = 0.0;                 // largest |a − b| over all channels, in 8-bit levels
    std::array<double, 4> maxDiffPerChannel{};
    int worstX = -1, worstY = -1;         // pixel with the largest difference (row 0 = top)
    std::int64_t pixelsOver = 0;          // pixels where some channel differs by more than the threshold
    double fractionOver = 0.0;            // pixelsOver / pixel count
    double ssim = 1.0;                    // mean SSIM on luminance (see ssimLuminance)
};

// `threshold` is in 8-bit levels: a pixel is "over" when any channel differs by more than it.
CompareStats compare(const LevelImage& a, const LevelImage& b, double threshold);

// Mean SSIM (Wang et al. 2004) of the Rec. 601 luma Y = 0.299 R + 0.587 G + 0.114 B (in levels,
// alpha ignored: the images are composited over an opaque background). Uniform 8×8 windows slid
// by one pixel (the original paper's non-Gaussian variant), C1 = (0.01·255)², C2 = (0.03·255)².
// Images smaller than 8 in some axis use one window of the whole image.
double ssimLuminance(const LevelImage& a, const LevelImage& b);

// |a − b| per RGB channel multiplied by `gain` (clamped to 255), alpha opaque; pixels whose
// difference is not zero but would round to black get at least level 1·gain, so no difference
// hides. Images of different size give an all-magenta image of a's size.
io::Image8 diffImage(const LevelImage& a, const LevelImage& b, double gain);

// Formats the statistics in one line, e.g. "3.10% of pixels over 2/255, max diff 17 at (10, 4), SSIM 0.9871".
std::string describe(const CompareStats& s, double threshold);

} // namespace mvr::test
