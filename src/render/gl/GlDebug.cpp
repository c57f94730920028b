#include "render/gl/GlDebug.h"

#include <glad/gl.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace mvr::gl {
namespace {

const char* sourceName(GLenum source) {
    switch (source) {
    case GL_DEBUG_SOURCE_API: return "api";
    case GL_DEBUG_SOURCE_WINDOW_SYSTEM: return "window-system";
    case GL_DEBUG_SOURCE_SHADER_COMPILER: return "shader-compiler";
    case GL_DEBUG_SOURCE_THIRD_PARTY: return "third-party";
    case GL_DEBUG_SOURCE_APPLICATION: return "application";
    default: return "other";
    }
}

const char* typeName(GLenum type) {
    switch (type) {
    case GL_DEBUG_TYPE_ERROR: return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR: return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR: return "undefined-behaviour";
    case GL_DEBUG_TYPE_PORTABILITY: return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE: return "performance";
    case GL_DEBUG_TYPE_MARKER: return "marker";
    default: return "other";
    }
}

const char* severityName(GLenum severity) {
    switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: return "high";
    case GL_DEBUG_SEVERITY_MEDIUM: return "medium";
    case GL_DEBUG_SEVERITY_LOW: return "low";
    default: return "notification";
    }
}

void GLAD_API_PTR onDebugMessage(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length,
                                 const GLchar* message, const void* /*user*/) {
    if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
    const int n = length >= 0 ? static_cast<int>(length) : static_cast<int>(std::strlen(message));
    std::fprintf(stderr, "[GL %s %s %s #%u] %.*s\n", severityName(severity), sourceName(source), typeName(type), id, n,
                 message);
}

} // namespace

bool glDebugRequested() {
    if (const char* env = std::getenv("MVR_GL_DEBUG"); env != nullptr && *env != '\0')
        return std::strcmp(env, "0") != 0;
#ifndef NDEBUG
    return true;
#else
    return false;
#endif
}

bool enableGlDebugOutput() {
    if (!glDebugRequested() || glad_glDebugMessageCallback == nullptr) return false;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(&onDebugMessage, nullptr);
    // Filtering in the driver saves the call for the (frequent) notifications.
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DEBUG_SEVERITY_NOTIFICATION, 0, nullptr, GL_FALSE);
    return true;
}

} // namespace mvr::gl
