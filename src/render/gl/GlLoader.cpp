#include "render/gl/GlLoader.h"

#include "render/gl/GlError.h"

#include <glad/gl.h>

#include <atomic>
#include <string>

namespace mvr::gl {
namespace {

std::atomic<std::uint64_t> g_generation{0};

struct CallbackAndUser {
    GlProc (*fn)(void*, const char*);
    void* user;
};

GLADapiproc viaFunction(void* user, const char* name) {
    return (*static_cast<const GlGetProcAddress*>(user))(name);
}

GLADapiproc viaCallback(void* user, const char* name) {
    auto* c = static_cast<CallbackAndUser*>(user);
    return c->fn(c->user, name);
}

void checkContext(int gladVersion) {
    if (glad_glGetString == nullptr)
        throw GlError("loadGl: getProcAddress(\"glGetString\") returned null — is a GL context current "
                      "and does the function belong to its API?");
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (version == nullptr)
        throw GlError("loadGl: glGetString(GL_VERSION) returned null — no GL context is current on this thread "
                      "(or libGL was linked before libOSMesa)");
    const int major = GLAD_VERSION_MAJOR(gladVersion);
    const int minor = GLAD_VERSION_MINOR(gladVersion);
    if (gladVersion == 0 || major < 4 || (major == 4 && minor < 5))
        throw GlError("loadGl: OpenGL 4.5 core is required, the current context reports \"" + std::string(version) +
                      "\"");
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    if ((profile & GL_CONTEXT_CORE_PROFILE_BIT) == 0)
        throw GlError("loadGl: OpenGL 4.5 core profile is required, the current context is \"" +
                      std::string(version) + "\" with profile mask " + std::to_string(profile) +
                      " (not core; request a core profile context)");
    // Spot-check a direct-state-access function: exactly the kind libOSMesa does not export, so a
    // getProcAddress that only resolves exported symbols is caught here, not at the first draw.
    if (glad_glCreateTextures == nullptr || glad_glNamedBufferStorage == nullptr ||
        glad_glDispatchCompute == nullptr)
        throw GlError("loadGl: the context reports \"" + std::string(version) +
                      "\" but getProcAddress did not resolve the GL 4.5 direct-state-access functions");
}

} // namespace

void loadGl(const GlGetProcAddress& getProcAddress) {
    if (!getProcAddress) throw GlError("loadGl: empty getProcAddress function");
    const int version = gladLoadGLUserPtr(&viaFunction, const_cast<GlGetProcAddress*>(&getProcAddress));
    ++g_generation; // even on failure: the pointers have changed, holders must reload
    checkContext(version);
}

void loadGl(GlProc (*getProcAddress)(void* user, const char* name), void* user) {
    if (getProcAddress == nullptr) throw GlError("loadGl: null getProcAddress function");
    CallbackAndUser c{getProcAddress, user};
    const int version = gladLoadGLUserPtr(&viaCallback, &c);
    ++g_generation;
    checkContext(version);
}

void loadGlFromObjectPointers(void* (*getProcAddress)(const char* name)) {
    if (getProcAddress == nullptr) throw GlError("loadGl: null getProcAddress function");
    // POSIX guarantees that object and function pointers convert (dlsym relies on it).
    loadGl([getProcAddress](const char* name) { return reinterpret_cast<GlProc>(getProcAddress(name)); });
}

std::uint64_t glLoadGeneration() { return g_generation.load(); }

} // namespace mvr::gl
