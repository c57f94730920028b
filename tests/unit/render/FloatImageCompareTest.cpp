// The float-image comparators themselves (render/FloatImageCompare.h; no GL): a non-finite value on the oracle side counts, and
// sizes are checked.
#include "render/FloatImageCompare.h"

#include <gtest/gtest.h>

namespace mvr::test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(FloatImageCompare, NonFiniteOnEitherSideIsOver) {
    for (int side = 0; side < 2; ++side)
        for (float bad : {kNaN, float(kInf), -float(kInf)}) {
            std::vector<float> gl(4 * 6, 0.5f), oracle = gl;
            (side ? oracle : gl)[4 * 3 + 1] = bad;
            const FloatDiff d = compareFloat(gl, oracle, 3, 2, 2.0 / 255);
            EXPECT_FALSE(d.sizeMismatch);
            EXPECT_EQ(d.over, 1u) << "side " << side;
            EXPECT_EQ(d.nonFinite, 1u);
            EXPECT_EQ(d.maxDiff, kInf);
            EXPECT_NE(d.worst.find("pixel (0, 1)"), std::string::npos) << d.worst;
            EXPECT_EQ(meanAbsDiff(gl, oracle), kInf);
        }
}

TEST(FloatImageCompare, SizesMustAgree) {
    const std::vector<float> a(4 * 6, 0.f), b(4 * 4, 0.f);
    EXPECT_TRUE(compareFloat(a, b, 3, 2, 0.1).sizeMismatch);
    EXPECT_TRUE(compareFloat(b, a, 3, 2, 0.1).sizeMismatch);
    EXPECT_EQ(compareFloat(a, b, 3, 2, 0.1).fractionOver, 1.0);
    EXPECT_TRUE(compareFloat(a, a, 2, 2, 0.1).sizeMismatch); // not width × height × 4
    EXPECT_FALSE(compareFloat(a, a, 3, 2, 0.1).sizeMismatch);
    EXPECT_EQ(meanAbsDiff(a, b), kInf);
}

TEST(FloatImageCompare, SelectsPixelsAndMeasuresTheLargestDifference) {
    std::vector<float> a(4 * 9, 0.f), b = a;
    a[4 * 4] = 0.5f;     // centre (1, 1)
    a[4 * 0 + 3] = 0.2f; // corner (0, 0), alpha
    const FloatDiff all = compareFloat(a, b, 3, 3, 0.1);
    EXPECT_EQ(all.over, 2u);
    EXPECT_DOUBLE_EQ(all.maxDiff, 0.5);
    const FloatDiff cross = compareFloat(a, b, 3, 3, 0.1, [](int x, int y) { return x == 1 || y == 1; });
    EXPECT_EQ(cross.pixels, 5u);
    EXPECT_EQ(cross.over, 1u);
    const FloatDiff corner = compareFloat(a, b, 3, 3, 0.1, [](int x, int y) { return x == 0 && y == 0; });
    EXPECT_FLOAT_EQ(float(corner.maxDiff), 0.2f);
}

} // namespace
} // namespace mvr::test
