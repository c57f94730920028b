#pragma once

#include "render/gl/GlLimits.h"
#include "render/gl/GlLoader.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mvr {

enum class GlBackend { OsMesa, Egl };

// "osmesa" / "egl" (case-insensitive); throws std::invalid_argument listing the choices (and the
// ones this build has). A known name is accepted even if this build lacks that backend.
GlBackend parseGlBackend(std::string_view name);
std::string_view glBackendName(GlBackend backend);
// The backends this build has, EGL first (the CMake options MVR_WITH_EGL and MVR_WITH_OSMESA
// decide; a build has at least one).
std::vector<GlBackend> availableGlBackends();
bool isGlBackendAvailable(GlBackend backend);
// The names of availableGlBackends() joined by `separator`, e.g. "egl, osmesa".
std::string availableGlBackendNames(std::string_view separator = ", ");
// parseGlBackend(), then throws std::invalid_argument naming the available backends if this build
// lacks the one named.
GlBackend parseAvailableGlBackend(std::string_view name);
// $MVR_GL if set (validated: a typo, or a backend this build lacks, throws instead of silently
// picking another one), else EGL, which keeps working where Mesa has dropped OSMesa and on real
// GPUs; a build without EGL uses OSMesa.
GlBackend defaultGlBackend();

// An OpenGL 4.5 core context without a window, for the CLI and tests. It has only a token 16×16
// default framebuffer (or none): render into your own gl::Framebuffer.
//
// glad's function pointers are process-wide, but OSMesa and EGL hand out different entry points.
// makeCurrent() therefore reloads them whenever the previously loaded set belongs to another
// backend (or somebody else called gl::loadGl since), and releases the thread's previously
// current headless context if that was of the other backend. So contexts of both backends can
// be used one after another in one process — but only one context is current per thread, and
// because the pointers are shared, threads must not use contexts of different backends at the
// same time.
class HeadlessContext {
public:
    // Creates the context, makes it current and loads GL. Throws gl::GlError saying which step
    // failed (for EGL: every display that was tried, with the eglGetError code name), or that
    // this build has no such backend (and which ones it has).
    static std::unique_ptr<HeadlessContext> create(GlBackend backend);
    static std::unique_ptr<HeadlessContext> create() { return create(defaultGlBackend()); }

    virtual ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    void makeCurrent();
    // Leaves the thread with no current context (if this one is current).
    void doneCurrent();
    bool isCurrent() const;

    GlBackend backend() const { return backend_; }
    // "<GL_RENDERER>, <GL_VERSION> (<backend detail>)", e.g.
    // "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6 (EGL surfaceless)".
    std::string description() const;
    // Queried once at creation.
    const gl::GlLimits& limits() const { return limits_; }
    // The backend's getProcAddress, e.g. for a second loader.
    virtual gl::GlProc getProcAddress(const char* name) const = 0;

protected:
    explicit HeadlessContext(GlBackend backend) : backend_(backend) {}
    // Finishes creation once the subclass holds a native context: makes it current, loads GL,
    // checks 4.5 core, queries the limits, enables debug output when asked for.
    void initialise();
    // A short note on how the context was made ("EGL surfaceless", "OSMesa 16x16").
    virtual std::string detail() const = 0;
    virtual void makeCurrentNative() = 0;
    virtual void releaseNative() = 0;

private:
    GlBackend backend_;
    gl::GlLimits limits_;
};

} // namespace mvr
