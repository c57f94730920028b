#pragma once

#include "render/HeadlessContext.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace mvr::test {

// A fresh headless context per test, for each backend: tests must not depend on state that a
// previous test left in a shared context.
class GlContextTest : public ::testing::TestWithParam<GlBackend> {
protected:
    void SetUp() override { context_ = HeadlessContext::create(GetParam()); }
    void TearDown() override { context_.reset(); }
    HeadlessContext& context() { return *context_; }

private:
    std::unique_ptr<HeadlessContext> context_;
};

// The backends this build has (HeadlessContext's availableGlBackends(): a build may lack EGL or
// OSMesa), for ::testing::ValuesIn. Tests instantiated over them exist only for those backends.
inline std::vector<GlBackend> testBackends() { return availableGlBackends(); }
// One backend for tests that need a context but do not compare backends: OSMesa if the build has
// it (deterministic llvmpipe everywhere), else EGL.
inline GlBackend anyTestBackend() {
    return isGlBackendAvailable(GlBackend::OsMesa) ? GlBackend::OsMesa : GlBackend::Egl;
}
inline std::string backendTestName(const ::testing::TestParamInfo<GlBackend>& info) {
    return info.param == GlBackend::OsMesa ? "OsMesa" : "Egl";
}

} // namespace mvr::test

// Instantiates a GlContextTest-style suite once per backend this build has.
#define MVR_INSTANTIATE_FOR_BACKENDS(Suite)                                                                   \
    INSTANTIATE_TEST_SUITE_P(Backends, Suite, ::testing::ValuesIn(::mvr::test::testBackends()),              \
                             ::mvr::test::backendTestName)
