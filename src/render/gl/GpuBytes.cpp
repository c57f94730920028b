#include "render/gl/GpuBytes.h"

#include <algorithm>
#include <atomic>

namespace mvr::gl {

namespace {
std::atomic<std::int64_t> gLive{0}, gPeak{0};
}

std::int64_t liveGpuBytes() { return gLive.load(); }
std::int64_t peakGpuBytes() { return gPeak.load(); }
void resetPeakGpuBytes() { gPeak.store(gLive.load()); }

void countGpuBytes(std::int64_t delta) {
    const std::int64_t now = gLive.fetch_add(delta) + delta;
    std::int64_t peak = gPeak.load();
    while (now > peak && !gPeak.compare_exchange_weak(peak, now)) {
    }
}

int bytesPerTexel(GLenum f) {
    switch (f) {
    case GL_R8: case GL_R8_SNORM: case GL_R8UI: case GL_R8I: return 1;
    case GL_R16: case GL_R16_SNORM: case GL_R16F: case GL_R16UI: case GL_R16I: case GL_RG8: case GL_RG8_SNORM:
    case GL_RG8UI: case GL_RG8I: case GL_DEPTH_COMPONENT16: return 2;
    case GL_RGB8: case GL_SRGB8: case GL_RGB8UI: case GL_RGB8I: return 3;
    case GL_R32F: case GL_R32UI: case GL_R32I: case GL_RG16: case GL_RG16_SNORM: case GL_RG16F: case GL_RG16UI:
    case GL_RG16I: case GL_RGBA8: case GL_SRGB8_ALPHA8: case GL_RGB10_A2: case GL_RGBA8_SNORM: case GL_RGBA8UI:
    case GL_RGBA8I: case GL_R11F_G11F_B10F: case GL_DEPTH_COMPONENT24: case GL_DEPTH_COMPONENT32F: return 4;
    case GL_RGB16: case GL_RGB16F: case GL_RGB16UI: case GL_RGB16I: return 6;
    case GL_RG32F: case GL_RG32UI: case GL_RG32I: case GL_RGBA16: case GL_RGBA16F: case GL_RGBA16UI: case GL_RGBA16I: return 8;
    case GL_RGB32F: case GL_RGB32UI: case GL_RGB32I: return 12;
    case GL_RGBA32F: case GL_RGBA32UI: case GL_RGBA32I: return 16;
    default: return 0;
    }
}

} // namespace mvr::gl
