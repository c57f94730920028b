#include "render/EglContext.h"

#include "render/gl/GlDebug.h"
#include "render/gl/GlError.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string_view>
#include <vector>

namespace mvr {
namespace {

std::string eglErrorName(EGLint error) {
    switch (error) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "EGL error 0x" + [&] {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", static_cast<unsigned>(error));
        return std::string(buf);
    }();
    }
}

// Space-separated extension lists; a name must match whole.
bool hasExtension(const char* list, std::string_view name) {
    if (list == nullptr) return false;
    std::string_view all(list);
    for (std::size_t pos = 0; (pos = all.find(name, pos)) != std::string_view::npos; pos += name.size()) {
        const bool startOk = pos == 0 || all[pos - 1] == ' ';
        const bool endOk = pos + name.size() == all.size() || all[pos + name.size()] == ' ';
        if (startOk && endOk) return true;
    }
    return false;
}

template <class F> F eglProc(const char* name) { return reinterpret_cast<F>(eglGetProcAddress(name)); }

// eglGetPlatformDisplay returns the same EGLDisplay for the same platform and device, and
// eglInitialize/eglTerminate are not reference counted, so terminating one context's display
// would pull it from under every other context on it. Displays therefore stay initialised until
// the process ends (what most EGL programs do): Mesa also unloads its driver on eglTerminate,
// so the next context would pay the driver and LLVM start-up again, and LeakSanitizer could no
// longer attribute the driver's never-freed caches to it (tests/lsan.supp).
bool initialiseDisplay(EGLDisplay display, EGLint& major, EGLint& minor) {
    return eglInitialize(display, &major, &minor) == EGL_TRUE;
}

struct Candidate {
    std::string name;                 // for messages: "surfaceless platform", "device 0 (…)", …
    std::function<EGLDisplay()> open; // EGL_NO_DISPLAY on failure
};

std::string platformFilter() {
    const char* env = std::getenv("MVR_EGL_PLATFORM");
    if (env == nullptr || *env == '\0') return {};
    const std::string value(env);
    if (value != "surfaceless" && value != "device" && value != "default")
        throw gl::GlError("environment variable MVR_EGL_PLATFORM=\"" + value +
                          "\" is not one of surfaceless, device, default");
    return value;
}

// The order: Mesa's surfaceless platform, then EGL devices, then the default display — except
// that a hardware EGL device (one without EGL_MESA_device_software, e.g. an NVIDIA GPU) comes
// first: on a GPU machine with Mesa installed, the surfaceless platform would silently give
// llvmpipe.
std::vector<Candidate> candidates(std::vector<std::string>& notes) {
    const std::string filter = platformFilter();
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS); // NULL without EGL_EXT_client_extensions
    if (client == nullptr) {
        eglGetError();
        notes.push_back("no EGL client extensions (EGL_EXT_client_extensions unsupported): platform displays unavailable");
    }
    auto getPlatformDisplayExt =
        hasExtension(client, "EGL_EXT_platform_base")
            ? eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT")
            : nullptr;
    auto getPlatformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYPROC>("eglGetPlatformDisplay");
    const auto platformDisplay = [=](EGLenum platform, void* native) -> EGLDisplay {
        if (getPlatformDisplayExt != nullptr) return getPlatformDisplayExt(platform, native, nullptr);
        if (getPlatformDisplay != nullptr) return getPlatformDisplay(platform, native, nullptr);
        return EGL_NO_DISPLAY;
    };
    const bool platforms = getPlatformDisplayExt != nullptr || getPlatformDisplay != nullptr;

    std::vector<Candidate> surfaceless, hardware, software, fallback;
    if (filter.empty() || filter == "surfaceless") {
        if (platforms && hasExtension(client, "EGL_MESA_platform_surfaceless"))
            surfaceless.push_back({"surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA)",
                                   [=] { return platformDisplay(EGL_PLATFORM_SURFACELESS_MESA, nullptr); }});
        else notes.push_back("surfaceless platform: EGL_MESA_platform_surfaceless not offered");
    }
    if (filter.empty() || filter == "device") {
        auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
        auto queryDeviceString = eglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
        if (platforms && queryDevices != nullptr && hasExtension(client, "EGL_EXT_platform_device")) {
            EGLint count = 0;
            std::vector<EGLDeviceEXT> devices;
            if (queryDevices(0, nullptr, &count) == EGL_TRUE && count > 0) {
                devices.resize(static_cast<std::size_t>(count));
                queryDevices(count, devices.data(), &count);
                devices.resize(static_cast<std::size_t>(count));
            } else {
                notes.push_back("device platform: eglQueryDevicesEXT found no device (" + eglErrorName(eglGetError()) + ")");
            }
            for (std::size_t i = 0; i < devices.size(); ++i) {
                EGLDeviceEXT device = devices[i];
                const char* extensions = queryDeviceString != nullptr ? queryDeviceString(device, EGL_EXTENSIONS) : nullptr;
                const bool isSoftware = hasExtension(extensions, "EGL_MESA_device_software");
                const char* file = hasExtension(extensions, "EGL_EXT_device_drm") && queryDeviceString != nullptr
                                       ? queryDeviceString(device, EGL_DRM_DEVICE_FILE_EXT)
                                       : nullptr;
                std::string name = "device " + std::to_string(i) + " (EGL_PLATFORM_DEVICE_EXT, " +
                                   (isSoftware ? std::string("software") : file != nullptr ? std::string(file) : "hardware") + ")";
                (isSoftware ? software : hardware)
                    .push_back({std::move(name), [=] { return platformDisplay(EGL_PLATFORM_DEVICE_EXT, device); }});
            }
        } else {
            notes.push_back("device platform: EGL_EXT_platform_device/eglQueryDevicesEXT not offered");
        }
    }
    if (filter.empty() || filter == "default")
        fallback.push_back({"default display (eglGetDisplay(EGL_DEFAULT_DISPLAY))", [] { return eglGetDisplay(EGL_DEFAULT_DISPLAY); }});

    std::vector<Candidate> all;
    for (auto* list : {&hardware, &surfaceless, &software, &fallback})
        for (auto& c : *list) all.push_back(std::move(c));
    return all;
}

} // namespace

EglContext::EglContext() : HeadlessContext(GlBackend::Egl) {
    std::vector<std::string> attempts;
    for (Candidate& candidate : candidates(attempts)) {
        const auto fail = [&](const std::string& step) {
            attempts.push_back(candidate.name + ": " + step + " failed (" + eglErrorName(eglGetError()) + ")");
        };
        EGLDisplay display = candidate.open();
        if (display == EGL_NO_DISPLAY) {
            fail("getting the display");
            continue;
        }
        EGLint major = 0, minor = 0;
        if (!initialiseDisplay(display, major, minor)) {
            fail("eglInitialize");
            continue;
        }
        if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
            fail("eglBindAPI(EGL_OPENGL_API)");
            continue;
        }
        const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
        const bool surfaceless = hasExtension(extensions, "EGL_KHR_surfaceless_context");
        const EGLint configAttribs[] = {EGL_SURFACE_TYPE, surfaceless ? 0 : EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint configs = 0;
        if (eglChooseConfig(display, configAttribs, &config, 1, &configs) != EGL_TRUE || configs < 1) {
            fail(std::string("eglChooseConfig(EGL_OPENGL_BIT") + (surfaceless ? "" : ", EGL_PBUFFER_BIT") + ")" +
                   (configs < 1 ? " — no matching config" : ""));
            continue;
        }
        // A debug context when debug output is wanted (llvmpipe prints more; GPUs only report to
        // debug contexts reliably); retried without if the driver refuses it.
        const bool khrCreateContext = hasExtension(extensions, "EGL_KHR_create_context");
        const bool debug = gl::glDebugRequested() && (khrCreateContext || major > 1 || minor >= 5);
        EGLContext context = EGL_NO_CONTEXT;
        for (const bool withDebug : {debug, false}) {
            std::vector<EGLint> attribs = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                           EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT};
            if (withDebug) {
                if (khrCreateContext) attribs.insert(attribs.end(), {EGL_CONTEXT_FLAGS_KHR, EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR});
                else attribs.insert(attribs.end(), {EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE});
            }
            attribs.push_back(EGL_NONE);
            context = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs.data());
            if (context != EGL_NO_CONTEXT || !withDebug) break;
        }
        if (context == EGL_NO_CONTEXT) {
            fail("eglCreateContext(OpenGL 4.5 core)");
            continue;
        }
        EGLSurface surface = EGL_NO_SURFACE;
        if (!surfaceless) {
            const EGLint pbufferAttribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
            surface = eglCreatePbufferSurface(display, config, pbufferAttribs);
            if (surface == EGL_NO_SURFACE) {
                fail("eglCreatePbufferSurface(16x16)");
                eglDestroyContext(display, context);
                continue;
            }
        }
        if (eglMakeCurrent(display, surface, surface, context) != EGL_TRUE) {
            fail("eglMakeCurrent");
            if (surface != EGL_NO_SURFACE) eglDestroySurface(display, surface);
            eglDestroyContext(display, context);
            continue;
        }
        // Made current only to prove the combination works; HeadlessContext::makeCurrent binds it
        // for real after releasing whatever context of the other backend is current.
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        display_ = display;
        context_ = context;
        surface_ = surface;
        const char* vendor = eglQueryString(display, EGL_VENDOR);
        how_ = "EGL " + std::to_string(major) + "." + std::to_string(minor) + " " + (vendor ? vendor : "?") + ", " +
               candidate.name + (surfaceless ? ", no surface" : ", 16x16 pbuffer");
        return;
    }
    std::string message = "EGL: could not create an OpenGL 4.5 core context";
    if (attempts.empty()) message += " (no display to try)";
    for (const auto& a : attempts) message += "\n  " + a;
    throw gl::GlError(message);
}

EglContext::~EglContext() {
    doneCurrent();
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglDestroyContext(display_, context_);
}

gl::GlProc EglContext::getProcAddress(const char* name) const { return eglGetProcAddress(name); }

std::string EglContext::detail() const { return how_; }

void EglContext::makeCurrentNative() {
    if (eglMakeCurrent(display_, surface_, surface_, context_) != EGL_TRUE)
        throw gl::GlError("EGL: eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
}

void EglContext::releaseNative() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

} // namespace mvr
