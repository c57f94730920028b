// The GL storage count of render/gl/GpuBytes.h (the GPU-table part of `mvr bench`'s memory budget):
// textures and buffers of known formats and sizes against their bytes worked out by hand, the
// high-water mark and its reset, and moves that must neither count twice nor lose a count.
#include "GlTestContext.h"

#include "render/gl/Buffer.h"
#include "render/gl/GpuBytes.h"
#include "render/gl/Texture.h"

#include <utility>

namespace mvr {
namespace {

using test::GlContextTest;

class GpuBytesTest : public GlContextTest {};

TEST_P(GpuBytesTest, TexturesAndBuffersCountTheirStorageWhileTheyLive) {
    const std::int64_t before = gl::liveGpuBytes();
    gl::resetPeakGpuBytes();
    {
        gl::Texture volume = gl::Texture::create3D(GL_RGBA32F, 10, 6, 4);            // 240 texels · 16 B
        gl::Texture ids = gl::Texture::create2D(GL_R8UI, 33, 7);                      // 231 texels · 1 B
        gl::Texture mips = gl::Texture::create2D(GL_RG32F, 8, 4, 3);                  // (32 + 8 + 2) texels · 8 B
        gl::Buffer buffer(1000, nullptr, GL_DYNAMIC_STORAGE_BIT);
        const std::int64_t expected = 240 * 16 + 231 + 42 * 8 + 1000;
        EXPECT_EQ(volume.storageBytes(), 240 * 16);
        EXPECT_EQ(mips.storageBytes(), 42 * 8);
        EXPECT_EQ(gl::liveGpuBytes() - before, expected);
        // A move hands the count over: nothing is added or lost.
        gl::Texture moved = std::move(volume);
        gl::Texture assigned;
        assigned = std::move(ids);
        gl::Buffer movedBuffer = std::move(buffer);
        EXPECT_EQ(gl::liveGpuBytes() - before, expected);
        // Replacing a texture releases the old one's bytes.
        moved = gl::Texture::create3D(GL_R32F, 2, 2, 2);
        EXPECT_EQ(gl::liveGpuBytes() - before, expected - 240 * 16 + 8 * 4);
        EXPECT_EQ(gl::peakGpuBytes() - before, expected + 8 * 4); // both lived for a moment
    }
    EXPECT_EQ(gl::liveGpuBytes(), before);
    EXPECT_GT(gl::peakGpuBytes(), before);
    gl::resetPeakGpuBytes();
    EXPECT_EQ(gl::peakGpuBytes(), before);
}

TEST(GpuBytes, BytesPerTexelOfTheSizedFormats) {
    EXPECT_EQ(gl::bytesPerTexel(GL_R8), 1);
    EXPECT_EQ(gl::bytesPerTexel(GL_RG16F), 4);
    EXPECT_EQ(gl::bytesPerTexel(GL_RGBA8), 4);
    EXPECT_EQ(gl::bytesPerTexel(GL_RG32F), 8);
    EXPECT_EQ(gl::bytesPerTexel(GL_RGB32F), 12);
    EXPECT_EQ(gl::bytesPerTexel(GL_RGBA32F), 16);
    EXPECT_EQ(gl::bytesPerTexel(GL_RGBA32UI), 16);
    EXPECT_EQ(gl::bytesPerTexel(GL_DEPTH_COMPONENT32F), 4);
    EXPECT_EQ(gl::bytesPerTexel(0x1234), 0);
}

MVR_INSTANTIATE_FOR_BACKENDS(GpuBytesTest);

} // namespace
} // namespace mvr
