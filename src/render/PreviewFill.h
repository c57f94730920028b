#pragma once
// The preview of a full-data run that is not done yet. Rays are resolved in the progressive
// order of RayPlanner (an ordered dither over 8×8 tiles: the tile's corner pixel first, then the
// corners of its 4×4 and 2×2 blocks, then the rest), so a pixel whose ray has nothing resolved
// yet shows the colour of the corner of its smallest block (2, 4 or 8 pixels wide) whose ray has:
// the image fills in coarse to fine instead of in stripes. Display only: a pixel's own ray
// overwrites it as soon as it has a resolved sample, and the finished image is never filled.
// `fillPendingPixels` is the CPU path and the oracle of shaders/modes/full_preview_fill.comp.
#include "pipeline/PositionCache.h"

#include <cstdint>
#include <vector>

namespace mvr {

// One byte per pixel (row 0 = top, like PlannedRay::pixel): 1 where the pixel's ray has no
// resolved sample and is not complete. Empty when no pixel is pending.
std::vector<std::uint8_t> pendingPixels(const pipeline::PositionCache& cache, int width, int height);

// rgba: width × height RGBA floats in GL row order (row 0 = bottom). Pending pixels take the
// colour of their nearest resolved block corner; pixels without one keep theirs.
void fillPendingPixels(float* rgba, int width, int height, const std::vector<std::uint8_t>& pending);

} // namespace mvr
