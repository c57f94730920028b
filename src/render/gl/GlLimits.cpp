#include "render/gl/GlLimits.h"

#include "render/gl/GlError.h"

#include <glad/gl.h>

#include <sstream>

namespace mvr::gl {
namespace {

std::string glString(GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return s != nullptr ? std::string(s) : std::string();
}

// 64-bit queries: the SSBO block size on real GPUs exceeds 2^31.
std::int64_t glInteger(GLenum name) {
    GLint64 v = 0;
    glGetInteger64v(name, &v);
    return v;
}

std::int64_t glIndexed(GLenum name, GLuint index) {
    GLint64 v = 0;
    glGetInteger64i_v(name, index, &v);
    return v;
}

} // namespace

GlLimits GlLimits::query() {
    if (glad_glGetString == nullptr) throw GlError("GlLimits::query: GL is not loaded (call loadGl first)");
    GlLimits l;
    l.vendor = glString(GL_VENDOR);
    l.renderer = glString(GL_RENDERER);
    l.version = glString(GL_VERSION);
    l.glslVersion = glString(GL_SHADING_LANGUAGE_VERSION);
    l.maxTextureSize = glInteger(GL_MAX_TEXTURE_SIZE);
    l.max3DTextureSize = glInteger(GL_MAX_3D_TEXTURE_SIZE);
    l.maxArrayTextureLayers = glInteger(GL_MAX_ARRAY_TEXTURE_LAYERS);
    l.maxShaderStorageBlockSize = glInteger(GL_MAX_SHADER_STORAGE_BLOCK_SIZE);
    l.maxShaderStorageBufferBindings = glInteger(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS);
    l.maxUniformBlockSize = glInteger(GL_MAX_UNIFORM_BLOCK_SIZE);
    for (GLuint i = 0; i < 3; ++i) {
        l.maxComputeWorkGroupCount[i] = glIndexed(GL_MAX_COMPUTE_WORK_GROUP_COUNT, i);
        l.maxComputeWorkGroupSize[i] = glIndexed(GL_MAX_COMPUTE_WORK_GROUP_SIZE, i);
    }
    l.maxComputeWorkGroupInvocations = glInteger(GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS);
    l.maxComputeSharedMemorySize = glInteger(GL_MAX_COMPUTE_SHARED_MEMORY_SIZE);
    l.maxFragmentTextureImageUnits = glInteger(GL_MAX_TEXTURE_IMAGE_UNITS);
    l.maxComputeTextureImageUnits = glInteger(GL_MAX_COMPUTE_TEXTURE_IMAGE_UNITS);
    l.maxCombinedTextureImageUnits = glInteger(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS);
    l.maxImageUnits = glInteger(GL_MAX_IMAGE_UNITS);
    l.maxColorAttachments = glInteger(GL_MAX_COLOR_ATTACHMENTS);
    l.maxDrawBuffers = glInteger(GL_MAX_DRAW_BUFFERS);
    return l;
}

std::string GlLimits::toString() const {
    std::ostringstream s;
    s << "GL_VENDOR: " << vendor << "\nGL_RENDERER: " << renderer << "\nGL_VERSION: " << version
      << "\nGL_SHADING_LANGUAGE_VERSION: " << glslVersion << "\nmax texture size: " << maxTextureSize
      << "\nmax 3-D texture size: " << max3DTextureSize << "\nmax array texture layers: " << maxArrayTextureLayers
      << "\nmax SSBO block size: " << maxShaderStorageBlockSize << " bytes"
      << "\nmax SSBO bindings: " << maxShaderStorageBufferBindings
      << "\nmax uniform block size: " << maxUniformBlockSize << " bytes"
      << "\nmax compute work-group count: " << maxComputeWorkGroupCount[0] << " x " << maxComputeWorkGroupCount[1]
      << " x " << maxComputeWorkGroupCount[2] << "\nmax compute work-group size: " << maxComputeWorkGroupSize[0]
      << " x " << maxComputeWorkGroupSize[1] << " x " << maxComputeWorkGroupSize[2]
      << "\nmax compute work-group invocations: " << maxComputeWorkGroupInvocations
      << "\nmax compute shared memory: " << maxComputeSharedMemorySize << " bytes"
      << "\nmax fragment texture image units: " << maxFragmentTextureImageUnits
      << "\nmax compute texture image units: " << maxComputeTextureImageUnits
      << "\nmax combined texture image units: " << maxCombinedTextureImageUnits
      << "\nmax image units: " << maxImageUnits << "\nmax colour attachments: " << maxColorAttachments
      << "\nmax draw buffers: " << maxDrawBuffers << '\n';
    return s.str();
}

} // namespace mvr::gl
