#pragma once

#include "render/HeadlessContext.h"

#include <cstdint>
#include <vector>

struct osmesa_context; // OSMesaContext without <GL/osmesa.h>, whose <GL/gl.h> clashes with glad

namespace mvr {

// Internal to HeadlessContext: Mesa's off-screen software renderer (llvmpipe), core 4.5.
class OsMesaContext final : public HeadlessContext {
public:
    OsMesaContext(); // throws gl::GlError
    ~OsMesaContext() override;

    gl::GlProc getProcAddress(const char* name) const override;

private:
    std::string detail() const override;
    void makeCurrentNative() override;
    void releaseNative() override;

    osmesa_context* context_ = nullptr;
    // OSMesaMakeCurrent needs a colour buffer; the renderer draws into its own FBOs, so a token
    // 16×16 RGBA8 one suffices.
    std::vector<std::uint8_t> buffer_;
};

} // namespace mvr
