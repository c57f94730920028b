#pragma once

#include <cstdint>
#include <functional>

namespace mvr::gl {

// The address type every context API hands out (OSMESAproc, eglGetProcAddress's result,
// QFunctionPointer and glad's GLADapiproc are all `void (*)()`).
using GlProc = void (*)();
using GlGetProcAddress = std::function<GlProc(const char* name)>;

// Loads every OpenGL 4.5 core entry point (plus the optional extensions glad was generated for)
// through `getProcAddress` into glad's process-wide function pointers. A context must be current.
// Throws GlError if glGetString cannot be resolved, or the current context is not a core-profile
// 4.5+ context (a compatibility context — what Qt silently hands out on some X servers — is
// refused: the renderer is written and tested against core only).
//
// The pointers are global, not per context: after switching to a context of another API
// (OSMesa ↔ EGL ↔ Qt), call loadGl again for it. HeadlessContext::makeCurrent does that.
void loadGl(const GlGetProcAddress& getProcAddress);

// The same with a C-style callback and a user pointer (e.g. a QOpenGLContext*).
void loadGl(GlProc (*getProcAddress)(void* user, const char* name), void* user);

// For loaders that return the address as void* (SDL_GL_GetProcAddress, glfwGetProcAddress-style
// wrappers). Function pointers (eglGetProcAddress, OSMesaGetProcAddress) go to the first overload.
void loadGlFromObjectPointers(void* (*getProcAddress)(const char* name));

// Incremented by every loadGl (a failed one too: it leaves glad's pointers changed); lets callers see whether someone else reloaded glad
// since they did (e.g. a Qt host loading between two headless renders).
std::uint64_t glLoadGeneration();

} // namespace mvr::gl
