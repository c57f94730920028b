#pragma once
// What this process's textures and buffers hold in the GL (their storage size as allocated, summed
// over every live gl::Texture and gl::Buffer of every context), and its high-water mark since the
// last reset: `mvr bench` divides its peak RSS by volume + index + this peak (src/bench/README.md).
#include <glad/gl.h>

#include <cstdint>

namespace mvr::gl {

std::int64_t liveGpuBytes();
std::int64_t peakGpuBytes();
void resetPeakGpuBytes(); // the mark := what is live now

// Bytes per texel of a sized internal format (0 for one outside the table).
int bytesPerTexel(GLenum internalFormat);

// Called by Texture and Buffer on allocation (+) and release (−).
void countGpuBytes(std::int64_t delta);

} // namespace mvr::gl
