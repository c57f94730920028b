#pragma once

#include "render/HeadlessContext.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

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

inline std::string backendTestName(const ::testing::TestParamInfo<GlBackend>& info) {
    return info.param == GlBackend::OsMesa ? "OsMesa" : "Egl";
}

} // namespace mvr::test

#define MVR_INSTANTIATE_FOR_BACKENDS(Suite)                                                                   \
    INSTANTIATE_TEST_SUITE_P(Backends, Suite, ::testing::Values(::mvr::GlBackend::OsMesa, ::mvr::GlBackend::Egl), \
                             ::mvr::test::backendTestName)
