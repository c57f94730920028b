// Unit tests of the harness's comparison and pass rule (ImageCompare, Tolerance), label `render`.
// The end-to-end self-tests (render.harness.*) run the tool; these pin the rules themselves.
#include "ImageCompare.h"
#include "Tolerance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mvr::test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Tolerance lenient() { // differences up to 255 levels pass (an infinite one or a NaN SSIM does not)
    Tolerance t;
    t.threshold = 255.0;
    t.maxFraction = 1.0;
    return t;
}

std::vector<float> grey(int w, int h, float v) { return std::vector<float>(std::size_t(w) * std::size_t(h) * 4, v); }

TEST(ImageCompare, FloatLevelsAreRawNotClamped) {
    const LevelImage l = levels(std::vector<float>{1.5f, -0.25f, kNaN, 0.5f}, 1, 1);
    EXPECT_DOUBLE_EQ(l.rgba[0], 1.5 * 255.0);
    EXPECT_DOUBLE_EQ(l.rgba[1], -0.25 * 255.0);
    EXPECT_TRUE(std::isnan(l.rgba[2]));
    EXPECT_DOUBLE_EQ(l.rgba[3], 0.5 * 255.0);
}

TEST(ImageCompare, CountsInvalidFloatValues) {
    const ValueCounts c = countInvalid({0.f, 1.f, 0.5f, kNaN, kInf, -kInf, 1.0001f, -0.f, -1e-7f});
    EXPECT_EQ(c.nonFinite, 3);
    EXPECT_EQ(c.outOfRange, 2);
    EXPECT_EQ(c.first, 3);
    EXPECT_EQ(countInvalid(grey(4, 4, 1.f)).first, -1);
}

TEST(ImageCompare, NonFiniteRenderedValueFailsEvenIfTheOracleMatchesItsClampedValue) {
    for (float bad : {kNaN, kInf, -kInf}) {
        std::vector<float> gpu = grey(4, 4, 0.f), cpu = grey(4, 4, 0.f);
        gpu[5] = bad; // clamped (non-finite → 0) it would equal the oracle
        const CompareStats s = compare(levels(gpu, 4, 4), levels(cpu, 4, 4), 2.0);
        EXPECT_EQ(s.nonFinite, 1);
        EXPECT_EQ(s.pixelsOver, 1);
        EXPECT_EQ(s.maxDiff, std::numeric_limits<double>::infinity());
        EXPECT_EQ(s.worstX, 1);
        EXPECT_EQ(s.worstY, 0);
        // (Whether it passes is not asked here: its infinite difference would fail any preset
        // anyway; the non-finite count's own rule is tested below.)
        EXPECT_NE(describe(s, 2.0).find("1 non-finite"), std::string::npos) << describe(s, 2.0);
    }
}

TEST(ImageCompare, NonFiniteOracleValueIsADifference) {
    std::vector<float> gpu = grey(4, 4, 0.f), cpu = grey(4, 4, 0.f);
    cpu[0] = kNaN; // std::max(d, NaN) would keep d = 0
    const CompareStats s = compare(levels(gpu, 4, 4), levels(cpu, 4, 4), 2.0);
    EXPECT_EQ(s.nonFinite, 0); // counted for the rendered side only
    EXPECT_EQ(s.pixelsOver, 1);
    EXPECT_EQ(s.maxDiff, std::numeric_limits<double>::infinity());
}

TEST(ImageCompare, OutOfRangeRenderedValuesFailEvenWhenBothSidesAgree) {
    std::vector<float> gpu = grey(4, 4, 0.5f);
    gpu[0] = 1.5f;
    gpu[6] = -0.25f;
    const CompareStats s = compare(levels(gpu, 4, 4), levels(gpu, 4, 4), 2.0);
    EXPECT_EQ(s.outOfRange, 2);
    EXPECT_EQ(s.maxDiff, 0.0);
    EXPECT_FALSE(passes(s, lenient()));
    EXPECT_NE(describe(s, 2.0).find("2 out-of-[0,1]"), std::string::npos) << describe(s, 2.0);
    // Raw, not clamped: 1.5 against an oracle 1.0 is a difference of 127.5 levels.
    std::vector<float> cpu = gpu;
    cpu[0] = 1.f;
    EXPECT_DOUBLE_EQ(compare(levels(gpu, 4, 4), levels(cpu, 4, 4), 2.0).maxDiff, 0.5 * 255.0);
}

TEST(ImageCompare, InvalidFloatCountsFailAnEightBitComparison) {
    const io::Image8 img{2, 2, std::vector<std::uint8_t>(16, 7)};
    CompareStats s = compare(levels(img), levels(img), 0.0);
    Tolerance exact;
    exact.threshold = 0.0;
    EXPECT_TRUE(passes(s, exact));
    addInvalid(s, countInvalid({kNaN, 0.f, 0.f, 0.f}));
    EXPECT_FALSE(passes(s, exact));
    CompareStats r = compare(levels(img), levels(img), 0.0);
    addInvalid(r, countInvalid({2.f, 0.f, 0.f, 0.f}));
    EXPECT_FALSE(passes(r, exact));
}

TEST(ImageCompare, DiffImageShowsAlphaOnlyDifferences) {
    io::Image8 a{2, 1, {10, 20, 30, 255, 10, 20, 30, 255}}, b = a;
    b.rgba[7] = 254; // pixel 1: alpha only, one level
    const io::Image8 d = diffImage(levels(a), levels(b), 16.0);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(d.rgba[std::size_t(c)], 0) << c;
        EXPECT_EQ(d.rgba[std::size_t(4 + c)], 16) << c;
    }
    EXPECT_EQ(d.rgba[7], 255); // the diff image itself is opaque
    // A colour difference larger than the alpha one keeps its own value.
    b.rgba[4] = 13;
    const io::Image8 e = diffImage(levels(a), levels(b), 16.0);
    EXPECT_EQ(e.rgba[4], 48);
    EXPECT_EQ(e.rgba[5], 16);
}

TEST(ImageCompare, DiffImageShowsNonFiniteDifferences) {
    std::vector<float> gpu = grey(2, 1, 0.f), cpu = grey(2, 1, 0.f);
    gpu[4] = kNaN;
    const io::Image8 d = diffImage(levels(gpu, 2, 1), levels(cpu, 2, 1), 16.0);
    EXPECT_EQ(d.rgba[0], 0);
    EXPECT_EQ(d.rgba[4], 255);
}

// The pass rule at its edges: exactly max_fraction of the pixels over passes, one more fails; a
// difference equal to the threshold is not over.
TEST(Tolerance, FractionAndThresholdBoundaries) {
    Tolerance t;
    t.threshold = 2.0;
    t.maxFraction = 10.0 / 1024.0;
    const io::Image8 base{32, 32, std::vector<std::uint8_t>(32 * 32 * 4, 100)};
    auto withOver = [&](int pixels, int delta) {
        io::Image8 o = base;
        for (int k = 0; k < pixels; ++k) o.rgba[std::size_t(4 * k * 97 % (32 * 32 * 4))] = std::uint8_t(100 + delta);
        return compare(levels(o), levels(base), t.threshold);
    };
    EXPECT_EQ(withOver(10, 3).pixelsOver, 10);
    EXPECT_TRUE(passes(withOver(10, 3), t));
    EXPECT_FALSE(passes(withOver(11, 3), t));
    EXPECT_EQ(withOver(500, 2).pixelsOver, 0);
    EXPECT_TRUE(passes(withOver(500, 2), t));
}

} // namespace
} // namespace mvr::test
