#include "render/OsMesaContext.h"

#include "render/gl/GlError.h"

// Only the OSMesa API is used here; all GL calls go through glad elsewhere.
#include <GL/osmesa.h>

#include <string>

namespace mvr {
namespace {
constexpr int kSize = 16;
// What to try instead: the other backend only where this build has it.
#ifdef MVR_HAVE_EGL
constexpr const char* kInstead = " (try MVR_GL=egl)";
#else
constexpr const char* kInstead = " (this build has no other backend: rebuild with -DMVR_WITH_EGL=ON, or use a Mesa "
                                 "whose libOSMesa offers core profiles)";
#endif
} // namespace

OsMesaContext::OsMesaContext() : HeadlessContext(GlBackend::OsMesa), buffer_(kSize * kSize * 4) {
    const int attribs[] = {OSMESA_FORMAT,       OSMESA_RGBA,         OSMESA_DEPTH_BITS,           0,
                           OSMESA_STENCIL_BITS, 0,                   OSMESA_ACCUM_BITS,           0,
                           OSMESA_PROFILE,      OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 4,
                           OSMESA_CONTEXT_MINOR_VERSION, 5,          0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr)
        throw gl::GlError(std::string("OSMesa: OSMesaCreateContextAttribs(core profile 4.5, RGBA) failed — this "
                                      "libOSMesa cannot make an OpenGL 4.5 core context") + kInstead);
}

OsMesaContext::~OsMesaContext() {
    doneCurrent();
    OSMesaDestroyContext(context_);
}

gl::GlProc OsMesaContext::getProcAddress(const char* name) const { return OSMesaGetProcAddress(name); }

std::string OsMesaContext::detail() const { return "OSMesa " + std::to_string(kSize) + "x" + std::to_string(kSize); }

void OsMesaContext::makeCurrentNative() {
    if (OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, kSize, kSize) != GL_TRUE)
        throw gl::GlError("OSMesa: OSMesaMakeCurrent failed");
}

void OsMesaContext::releaseNative() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }

} // namespace mvr
