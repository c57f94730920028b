#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace mvr::gl {

// What the current driver allows, as it reports it. Sizes differ by orders of magnitude between
// llvmpipe (one SSBO binding ≤ 128 MiB) and real GPUs; plans (batching, atlas layout, work-group
// sizes) are made from these numbers, never from assumed constants.
struct GlLimits {
    std::string vendor;   // GL_VENDOR
    std::string renderer; // GL_RENDERER
    std::string version;  // GL_VERSION
    std::string glslVersion; // GL_SHADING_LANGUAGE_VERSION

    std::int64_t maxTextureSize = 0;           // 1-D/2-D width and height
    std::int64_t max3DTextureSize = 0;         // each 3-D dimension
    std::int64_t maxArrayTextureLayers = 0;
    std::int64_t maxShaderStorageBlockSize = 0; // bytes one SSBO binding may expose
    std::int64_t maxShaderStorageBufferBindings = 0;
    std::int64_t maxUniformBlockSize = 0;       // bytes
    std::array<std::int64_t, 3> maxComputeWorkGroupCount{};
    std::array<std::int64_t, 3> maxComputeWorkGroupSize{};
    std::int64_t maxComputeWorkGroupInvocations = 0;
    std::int64_t maxComputeSharedMemorySize = 0; // bytes
    std::int64_t maxFragmentTextureImageUnits = 0;
    std::int64_t maxComputeTextureImageUnits = 0;
    std::int64_t maxCombinedTextureImageUnits = 0;
    std::int64_t maxImageUnits = 0;
    std::int64_t maxColorAttachments = 0;
    std::int64_t maxDrawBuffers = 0;

    // Queries the current context (glad must be loaded for it).
    static GlLimits query();

    // One line per value, for `mvr info` and test logs.
    std::string toString() const;
};

} // namespace mvr::gl
