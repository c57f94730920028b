#pragma once

#include "render/HeadlessContext.h"

#include <string>

namespace mvr {

// Internal to HeadlessContext: an EGL context without a window — Mesa's surfaceless platform
// (llvmpipe or a Mesa GPU driver), an EGL device (NVIDIA without X), or the default display.
// EGL handles are kept as void* so that this header needs no EGL headers.
class EglContext final : public HeadlessContext {
public:
    // Tries the candidate displays in order (see EglContext.cpp) and throws gl::GlError listing
    // every attempt and why it failed. $MVR_EGL_PLATFORM=surfaceless|device|default restricts
    // the search to one kind.
    EglContext();
    ~EglContext() override;

    gl::GlProc getProcAddress(const char* name) const override;

private:
    std::string detail() const override;
    void makeCurrentNative() override;
    void releaseNative() override;

    void* display_ = nullptr;
    void* context_ = nullptr;
    void* surface_ = nullptr; // EGL_NO_SURFACE with EGL_KHR_surfaceless_context, else a 16×16 pbuffer
    std::string how_;         // which display and surface were used, for description()
};

} // namespace mvr
