#include "core/Embedding.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace mvr;

TEST(Embedding, NormalisesWithTrueMinAndMax) {
    // All-negative axis: the reference's FLT_MIN maxima made this range wrong (docs/decisions.md D6).
    Embedding e({-4.f, -10.f, -2.f, -30.f, -3.f, -20.f});
    EXPECT_DOUBLE_EQ(e.bounds().minX, -4.0);
    EXPECT_DOUBLE_EQ(e.bounds().maxX, -2.0);
    EXPECT_DOUBLE_EQ(e.bounds().minY, -30.0);
    EXPECT_DOUBLE_EQ(e.normalized(0).x, 0.0);
    EXPECT_DOUBLE_EQ(e.normalized(1).x, 1.0);
    EXPECT_DOUBLE_EQ(e.normalized(2).x, 0.5);
    EXPECT_DOUBLE_EQ(e.normalized(0).y, 1.0);
    EXPECT_DOUBLE_EQ(e.normalized(2).y, 0.5);
}

TEST(Embedding, ConstantAxisMapsToCentreWithoutDivisionByZero) {
    Embedding e({1.f, 7.f, 2.f, 7.f, 3.f, 7.f});
    for (int i = 0; i < 3; ++i) {
        EXPECT_DOUBLE_EQ(e.normalized(i).y, 0.5);
        EXPECT_TRUE(std::isfinite(e.normalized(i).x));
    }
    const auto all = e.normalizedAll();
    EXPECT_FLOAT_EQ(all[2], 0.5f);
    EXPECT_FLOAT_EQ(all[3], 0.5f);
}

TEST(Embedding, RejectsNaNInfOddLengthAndEmpty) {
    EXPECT_THROW(Embedding(std::vector<float>{}), InputError);
    EXPECT_THROW(Embedding({1.f, 2.f, 3.f}), InputError);
    try {
        Embedding({1.f, 2.f, std::numeric_limits<float>::infinity(), 0.f}, "emb.npy");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "emb.npy");
        EXPECT_EQ(e.field(), "x");
        EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos);
    }
}

TEST(Embedding, RequireSizeNamesBothCounts) {
    Embedding e({0.f, 0.f, 1.f, 1.f}, "e.csv");
    EXPECT_NO_THROW(e.requireSize(2));
    try {
        e.requireSize(8);
        FAIL();
    } catch (const InputError& err) {
        const std::string m = err.what();
        EXPECT_NE(m.find("8 points"), std::string::npos);
        EXPECT_NE(m.find("2 points"), std::string::npos);
    }
}
