#include "core/Error.h"
#include "core/RenderSettings.h"

#include <gtest/gtest.h>

using namespace mvr;

TEST(RenderSettings, ModeNamesRoundTrip) {
    for (const ModeInfo& i : modeTable()) EXPECT_EQ(parseRenderMode(renderModeName(i.mode)), i.mode);
    EXPECT_FALSE(parseRenderMode("smooth-nn").has_value());
    EXPECT_TRUE(isMaterialMode(RenderMode::MaterialFull));
    EXPECT_FALSE(isMaterialMode(RenderMode::Full));
    EXPECT_TRUE(isFullDataMode(RenderMode::MaterialFull));
}

TEST(RenderSettings, ReferencePresetMatchesTheReferencePlugin) {
    const FullDataParams r = FullDataParams::reference();
    EXPECT_EQ(r.backend, AnnBackend::Hnsw);
    EXPECT_EQ(r.M, 16);
    EXPECT_EQ(r.efConstruction, 32);
    EXPECT_EQ(r.ef, 8);
    EXPECT_EQ(r.k, 1);
    EXPECT_TRUE(r.librarySearch); // the reference plugin's searchKnn, not mvr's search
    EXPECT_FALSE(FullDataParams::defaults().librarySearch);
    EXPECT_NE(FullDataParams::defaults(), r);
}

TEST(RenderSettings, ValidateChecksMipDimensionAgainstD) {
    RenderSettings s;
    s.mipDimension = 3;
    EXPECT_NO_THROW(s.validate("x", 4));
    EXPECT_THROW(s.validate("x", 3), InputError);
    s.mipDimension = 0;
    s.clipMin = {0.6, 0, 0};
    s.clipMax = {0.5, 1, 1};
    EXPECT_THROW(s.validate("x"), InputError);
}
