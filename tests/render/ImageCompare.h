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
    std::vector<double> rgba; // width·height·4; [0, 255] for a valid image (floats: see levels())
};
LevelImage levels(const io::Image8& img);
// The raw floats scaled by 255: not rounded, not clamped, NaN/±Inf kept, so a comparison sees a
// value outside [0, 1] or a non-finite one instead of the clamped value readImage would give.
LevelImage levels(const std::vector<float>& rgba, int width, int height);
// Rounded and clamped like Renderer::readImage (non-finite → 0); for writing failure images only.
io::Image8 toImage8(const std::vector<float>& rgba, int width, int height);

// Values of a float image that no valid rendering contains.
struct ValueCounts {
    std::int64_t nonFinite = 0;  // NaN or ±Inf
    std::int64_t outOfRange = 0; // finite but outside [0, 1]
    std::int64_t first = -1;     // index (into rgba) of the first such value, −1 if none
};
ValueCounts countInvalid(const std::vector<float>& rgba);

struct CompareStats {
    bool sizeMismatch = false;
    double maxDiff = 0.0;                 // largest |a − b| over all channels, in 8-bit levels
    std::array<double, 4> maxDiffPerChannel{};
    int worstX = -1, worstY = -1;         // pixel with the largest difference (row 0 = top)
    std::int64_t pixelsOver = 0;          // pixels where some channel differs by more than the threshold
    double fractionOver = 0.0;            // pixelsOver / pixel count
    double ssim = 1.0;                    // mean SSIM on luminance (see ssimLuminance)
    // Values of the rendered image (`a`) that are NaN/±Inf, or finite but outside [0, 255] levels
    // (= [0, 1] in float). Any of them fails the comparison (Tolerance.h passes()), whatever the
    // other image holds. For an 8-bit comparison the caller adds the rendered float image's counts
    // (addInvalid), since the 8-bit image was clamped on readback.
    std::int64_t nonFinite = 0;
    std::int64_t outOfRange = 0;
};

// `threshold` is in 8-bit levels: a pixel is "over" when any channel differs by more than it.
// A channel where either side is non-finite differs by +Inf (so the pixel is over and maxDiff is
// infinite); a.rgba's invalid values are counted in nonFinite/outOfRange.
CompareStats compare(const LevelImage& a, const LevelImage& b, double threshold);
void addInvalid(CompareStats& s, const ValueCounts& c);

// Mean SSIM (Wang et al. 2004) of the Rec. 601 luma Y = 0.299 R + 0.587 G + 0.114 B (in levels,
// alpha ignored: the images are composited over an opaque background). Uniform 8×8 windows slid
// by one pixel (the original paper's non-Gaussian variant), C1 = (0.01·255)², C2 = (0.03·255)².
// Images smaller than 8 in some axis use one window of the whole image.
double ssimLuminance(const LevelImage& a, const LevelImage& b);

// |a − b| per RGB channel multiplied by `gain` (clamped to 255), alpha opaque; an alpha difference
// shows in all three channels (each is max(|Δc|, |ΔA|)·gain, so an alpha-only difference is grey).
// Pixels whose difference is not zero but would round to black get at least level 1·gain, and a
// non-finite difference is 255, so no difference hides. Images of different size give an
// all-magenta image of a's size.
io::Image8 diffImage(const LevelImage& a, const LevelImage& b, double gain);

// Formats the statistics in one line, e.g. "3.10% of pixels over 2/255, max diff 17 at (10, 4), SSIM 0.9871";
// invalid values of the rendered image are named first ("2 non-finite and 1 out-of-[0,1] values in the
// rendered float image; ...").
std::string describe(const CompareStats& s, double threshold);

} // namespace mvr::test
