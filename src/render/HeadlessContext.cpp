#include "render/HeadlessContext.h"

#ifdef MVR_HAVE_EGL
#include "render/EglContext.h"
#endif
#ifdef MVR_HAVE_OSMESA
#include "render/OsMesaContext.h"
#endif
#include "render/gl/GlDebug.h"
#include "render/gl/GlError.h"

#if !defined(MVR_HAVE_EGL) && !defined(MVR_HAVE_OSMESA)
#error "mvr_render needs at least one headless GL backend: MVR_HAVE_EGL or MVR_HAVE_OSMESA"
#endif

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <stdexcept>

namespace mvr {
namespace {

// Which backend's entry points glad holds, and at which load generation they were loaded (a
// host's own gl::loadGl in between makes them stale even for the same backend).
std::mutex g_loadMutex;
std::optional<GlBackend> g_loadedBackend;
std::uint64_t g_loadedGeneration = 0;

thread_local HeadlessContext* t_current = nullptr;

} // namespace

GlBackend parseGlBackend(std::string_view name) {
    std::string lower(name);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower == "osmesa") return GlBackend::OsMesa;
    if (lower == "egl") return GlBackend::Egl;
    throw std::invalid_argument("unknown GL backend \"" + std::string(name) +
                                "\" (choices: osmesa, egl; this build has: " + availableGlBackendNames() + ")");
}

std::string_view glBackendName(GlBackend backend) { return backend == GlBackend::OsMesa ? "osmesa" : "egl"; }

std::vector<GlBackend> availableGlBackends() {
    std::vector<GlBackend> backends;
#ifdef MVR_HAVE_EGL
    backends.push_back(GlBackend::Egl);
#endif
#ifdef MVR_HAVE_OSMESA
    backends.push_back(GlBackend::OsMesa);
#endif
    return backends;
}

bool isGlBackendAvailable(GlBackend backend) {
    const std::vector<GlBackend> backends = availableGlBackends();
    return std::find(backends.begin(), backends.end(), backend) != backends.end();
}

std::string availableGlBackendNames(std::string_view separator) {
    std::string names;
    for (GlBackend backend : availableGlBackends()) {
        if (!names.empty()) names += separator;
        names += glBackendName(backend);
    }
    return names;
}

namespace {

std::string unavailableMessage(GlBackend backend) {
    return "this build of mvr has no " + std::string(glBackendName(backend)) +
           " GL backend (it was built without it); it has: " + availableGlBackendNames();
}

} // namespace

GlBackend parseAvailableGlBackend(std::string_view name) {
    const GlBackend backend = parseGlBackend(name);
    if (!isGlBackendAvailable(backend)) throw std::invalid_argument(unavailableMessage(backend));
    return backend;
}

GlBackend defaultGlBackend() {
    if (const char* env = std::getenv("MVR_GL"); env != nullptr && *env != '\0') {
        try {
            return parseAvailableGlBackend(env);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("environment variable MVR_GL: ") + e.what());
        }
    }
    return availableGlBackends().front();
}

std::unique_ptr<HeadlessContext> HeadlessContext::create(GlBackend backend) {
    std::unique_ptr<HeadlessContext> context;
#ifdef MVR_HAVE_OSMESA
    if (backend == GlBackend::OsMesa) context = std::make_unique<OsMesaContext>();
#endif
#ifdef MVR_HAVE_EGL
    if (backend == GlBackend::Egl) context = std::make_unique<EglContext>();
#endif
    if (!context) throw gl::GlError(unavailableMessage(backend));
    context->initialise();
    return context;
}

HeadlessContext::~HeadlessContext() = default;

void HeadlessContext::initialise() {
    {
        // Always load for a new context: loadGl is where the 4.5-core check happens.
        const std::lock_guard lock(g_loadMutex);
        g_loadedBackend.reset();
    }
    makeCurrent();
    limits_ = gl::GlLimits::query();
    gl::enableGlDebugOutput();
}

void HeadlessContext::makeCurrent() {
    if (t_current != nullptr && t_current != this && t_current->backend_ != backend_) {
        // The two backends share Mesa's libglapi "current context" slot; leaving the other one
        // bound would let its make-current short-cut (same context again) skip rebinding later.
        t_current->releaseNative();
        t_current = nullptr;
    }
    makeCurrentNative();
    t_current = this;
    const std::lock_guard lock(g_loadMutex);
    if (g_loadedBackend != backend_ || g_loadedGeneration != gl::glLoadGeneration()) {
        gl::loadGl([this](const char* name) { return getProcAddress(name); });
        g_loadedBackend = backend_;
        g_loadedGeneration = gl::glLoadGeneration();
    }
}

void HeadlessContext::doneCurrent() {
    if (t_current == this) {
        releaseNative();
        t_current = nullptr;
    }
}

bool HeadlessContext::isCurrent() const { return t_current == this; }

std::string HeadlessContext::description() const {
    return limits_.renderer + ", " + limits_.version + " (" + detail() + ")";
}

} // namespace mvr
