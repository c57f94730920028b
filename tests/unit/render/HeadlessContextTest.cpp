#include "GlTestContext.h"

#include "render/gl/Framebuffer.h"
#include "render/gl/GlError.h"
#include "render/gl/Texture.h"

#include <glad/gl.h>

#include <cstdlib>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mvr {
namespace {

using test::GlContextTest;

TEST(HeadlessBackend, ParseAcceptsBothNamesAndListsChoicesOnError) {
    EXPECT_EQ(parseGlBackend("osmesa"), GlBackend::OsMesa);
    EXPECT_EQ(parseGlBackend("EGL"), GlBackend::Egl);
    try {
        (void)parseGlBackend("glx");
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("osmesa"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("egl"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("glx"), std::string::npos);
    }
}

TEST(HeadlessBackend, DefaultFollowsEnvironment) {
    const char* saved = std::getenv("MVR_GL");
    const std::string savedValue = saved != nullptr ? saved : "";
    ::unsetenv("MVR_GL");
    // EGL unless the build lacks it.
    EXPECT_EQ(defaultGlBackend(), isGlBackendAvailable(GlBackend::Egl) ? GlBackend::Egl : GlBackend::OsMesa);
    for (GlBackend b : {GlBackend::OsMesa, GlBackend::Egl}) {
        ::setenv("MVR_GL", std::string(glBackendName(b)).c_str(), 1);
        if (isGlBackendAvailable(b)) {
            EXPECT_EQ(defaultGlBackend(), b);
        } else {
            EXPECT_THROW((void)defaultGlBackend(), std::invalid_argument);
        }
    }
    ::setenv("MVR_GL", "vulkan", 1);
    EXPECT_THROW((void)defaultGlBackend(), std::invalid_argument);
    if (saved != nullptr) ::setenv("MVR_GL", savedValue.c_str(), 1);
    else ::unsetenv("MVR_GL");
}

TEST(HeadlessBackend, AvailableBackendsMatchTheBuild) {
    const std::vector<GlBackend> backends = availableGlBackends();
    ASSERT_FALSE(backends.empty());
    std::string names;
    for (GlBackend b : backends) {
        EXPECT_TRUE(isGlBackendAvailable(b));
        names += (names.empty() ? "" : ", ") + std::string(glBackendName(b));
    }
    EXPECT_EQ(availableGlBackendNames(), names);
    if (isGlBackendAvailable(GlBackend::Egl)) {
        EXPECT_EQ(backends.front(), GlBackend::Egl);
    }
}

// A backend the build lacks: parsing its name works, asking for it says what the build has. Only
// compiled into a build that lacks one (MVR_TEST_GL_BACKENDS, tests/unit/CMakeLists.txt).
#if MVR_TEST_GL_BACKENDS < 2
TEST(HeadlessBackend, MissingBackendNamesTheAvailableOnes) {
    std::optional<GlBackend> missing;
    for (GlBackend b : {GlBackend::OsMesa, GlBackend::Egl}) {
        if (!isGlBackendAvailable(b)) missing = b;
    }
    ASSERT_TRUE(missing) << "the build was configured with one backend";
    const std::string name(glBackendName(*missing));
    EXPECT_EQ(parseGlBackend(name), *missing);
    try {
        (void)parseAvailableGlBackend(name);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("no " + name), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(availableGlBackendNames()), std::string::npos) << e.what();
    }
    try {
        (void)HeadlessContext::create(*missing);
        FAIL() << "no exception";
    } catch (const gl::GlError& e) {
        EXPECT_NE(std::string(e.what()).find("no " + name), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(availableGlBackendNames()), std::string::npos) << e.what();
    }
}
#endif

using HeadlessContextTest = GlContextTest;

TEST_P(HeadlessContextTest, ReportsGl45Core) {
    EXPECT_EQ(context().backend(), GetParam());
    EXPECT_TRUE(context().isCurrent());
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_TRUE(major > 4 || (major == 4 && minor >= 5)) << major << "." << minor;
    EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0);
    const std::string description = context().description();
    EXPECT_NE(description.find(context().limits().renderer), std::string::npos);
    EXPECT_NE(description.find(context().limits().version), std::string::npos);
    std::cout << "[" << glBackendName(GetParam()) << "] " << description << '\n';
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(HeadlessContextTest, LimitsArePlausible) {
    const gl::GlLimits& l = context().limits();
    EXPECT_FALSE(l.vendor.empty());
    EXPECT_FALSE(l.renderer.empty());
    EXPECT_GE(l.max3DTextureSize, 256);
    EXPECT_GE(l.maxTextureSize, 1024);
    EXPECT_GE(l.maxArrayTextureLayers, 256);
    EXPECT_GE(l.maxShaderStorageBlockSize, 16ll << 20);
    EXPECT_GE(l.maxShaderStorageBufferBindings, 8);
    for (int i = 0; i < 3; ++i) {
        EXPECT_GE(l.maxComputeWorkGroupCount[static_cast<std::size_t>(i)], 65535);
        EXPECT_GE(l.maxComputeWorkGroupSize[static_cast<std::size_t>(i)], 64);
    }
    EXPECT_GE(l.maxComputeWorkGroupInvocations, 1024);
    EXPECT_GE(l.maxComputeSharedMemorySize, 32768);
    EXPECT_GE(l.maxFragmentTextureImageUnits, 16);
    EXPECT_GE(l.maxComputeTextureImageUnits, 16);
    EXPECT_NE(l.toString().find("max SSBO block size"), std::string::npos);
}

MVR_INSTANTIATE_FOR_BACKENDS(HeadlessContextTest);

// Draws something that depends on GL working; returns the cleared colour read back.
float clearAndRead(float value) {
    auto tex = gl::Texture::create2D(GL_R32F, 4, 4);
    gl::Framebuffer fb;
    fb.attachColor(0, tex);
    fb.checkComplete();
    const float colour[4] = {value, 0, 0, 0};
    glClearNamedFramebufferfv(fb.id(), GL_COLOR, 0, colour);
    return tex.download<float>()[5];
}

// Switching needs both backends: only compiled into a build that has them.
#if MVR_TEST_GL_BACKENDS == 2
TEST(HeadlessSwitching, OsMesaThenEglThenOsMesaInOneProcess) {
    auto osmesa = HeadlessContext::create(GlBackend::OsMesa);
    EXPECT_FLOAT_EQ(clearAndRead(1.5f), 1.5f);
    auto osmesaTexture = gl::Texture::create2D(GL_R32F, 2, 2);
    osmesaTexture.upload(std::vector<float>{1, 2, 3, 4});

    auto egl = HeadlessContext::create(GlBackend::Egl);
    EXPECT_TRUE(egl->isCurrent());
    EXPECT_FALSE(osmesa->isCurrent());
    EXPECT_FLOAT_EQ(clearAndRead(2.5f), 2.5f);

    osmesa->makeCurrent();
    EXPECT_FLOAT_EQ(clearAndRead(3.5f), 3.5f);
    // The first context's objects survived the detour through EGL.
    EXPECT_EQ(osmesaTexture.download<float>(), (std::vector<float>{1, 2, 3, 4}));
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

    egl->makeCurrent();
    EXPECT_FLOAT_EQ(clearAndRead(4.5f), 4.5f);
    egl.reset(); // destroying the current context leaves none current

    osmesa->makeCurrent();
    EXPECT_FLOAT_EQ(clearAndRead(5.5f), 5.5f);
    // Texture deleted while its own context is current.
    osmesaTexture = gl::Texture();
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

    // A second context of the same backend, then back: objects are per context.
    auto osmesa2 = HeadlessContext::create(GlBackend::OsMesa);
    EXPECT_FLOAT_EQ(clearAndRead(6.5f), 6.5f);
    osmesa->makeCurrent();
    EXPECT_FLOAT_EQ(clearAndRead(7.5f), 7.5f);
}
#endif

gl::GlProc nullProc(void*, const char*) { return nullptr; }
void* objectProc(const char*) { return nullptr; }

TEST(HeadlessLoader, FailedLoadThrowsAndMakeCurrentRecovers) {
    auto context = HeadlessContext::create(test::anyTestBackend());
    EXPECT_THROW(gl::loadGl(&nullProc, nullptr), gl::GlError);
    EXPECT_THROW(gl::loadGl([](const char*) -> gl::GlProc { return nullptr; }), gl::GlError);
    EXPECT_THROW(gl::loadGlFromObjectPointers(&objectProc), gl::GlError);
    context->makeCurrent(); // sees the changed load generation and reloads
    EXPECT_FLOAT_EQ(clearAndRead(1.25f), 1.25f);
    // A host-style load through the C callback form works too.
    gl::loadGl([](void* user, const char* name) { return static_cast<HeadlessContext*>(user)->getProcAddress(name); },
               context.get());
    EXPECT_FLOAT_EQ(clearAndRead(2.25f), 2.25f);
}

#if MVR_TEST_GL_BACKENDS == 2
TEST(HeadlessSwitching, EglThenOsMesaThenEgl) {
    auto egl = HeadlessContext::create(GlBackend::Egl);
    EXPECT_FLOAT_EQ(clearAndRead(1.0f), 1.0f);
    {
        auto osmesa = HeadlessContext::create(GlBackend::OsMesa);
        EXPECT_FLOAT_EQ(clearAndRead(2.0f), 2.0f);
    }
    egl->makeCurrent();
    EXPECT_FLOAT_EQ(clearAndRead(3.0f), 3.0f);
    auto egl2 = HeadlessContext::create(GlBackend::Egl);
    EXPECT_FLOAT_EQ(clearAndRead(4.0f), 4.0f);
    egl.reset(); // the shared display must stay initialised for egl2
    egl2->makeCurrent();
    EXPECT_FLOAT_EQ(clearAndRead(5.0f), 5.0f);
}
#endif

} // namespace
} // namespace mvr
