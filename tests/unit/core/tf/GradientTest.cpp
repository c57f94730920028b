// AlphaGradient::factor against values worked out by hand from the formula in AlphaGradient.h:
// band g = exp(−(X−½)²/(2·0.117²)), radial g = exp(−((X−½)²+(Y−½)²)/(2·0.166²)).
#include "core/AlphaGradient.h"
#include "core/TransferFunction.h"

#include "core/tf/TfTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvr {
namespace {

// exp(−0.25²/(2·0.117²)): the band a quarter of the image away from its peak.
constexpr double kBandQuarter = 0.10199261737871136;
// exp(−0.1²/(2·0.117²))
constexpr double kBandTenth = 0.6940184210602035;
// exp(−0.5²/(2·0.117²)): the band at the image border.
constexpr double kBandHalf = 1.0821188141504728e-4;
// exp(−(0.25²+0.25²)/(2·0.166²))
constexpr double kRadialQuarterDiag = 0.10350777183590211;
// exp(−0.1²/(2·0.166²))
constexpr double kRadialTenth = 0.8340610429539564;
constexpr double kTol = 1e-12;

AlphaGradient band() {
    AlphaGradient g;
    g.enabled = true;
    g.type = GradientType::Band;
    return g;
}

AlphaGradient radial() {
    AlphaGradient g = band();
    g.type = GradientType::Radial;
    return g;
}

TEST(GradientFactor, DisabledIsOneEverywhere) {
    AlphaGradient g; // disabled by default
    g.xOffset = 0.9;
    g.width = 0.1;
    EXPECT_EQ(g.factor(0.5, 0.5), 1.0);
    EXPECT_EQ(g.factor(0.0, 1.0), 1.0);
    EXPECT_EQ(g.factor(-3.0, 7.0), 1.0); // even far outside the region
}

TEST(GradientFactor, BandPeaksAtCentreAndVariesAlongSOnly) {
    const AlphaGradient g = band();
    EXPECT_NEAR(g.factor(0.5, 0.5), 1.0, kTol);
    EXPECT_NEAR(g.factor(0.5, 0.05), 1.0, kTol);
    EXPECT_NEAR(g.factor(0.75, 0.5), kBandQuarter, kTol);
    EXPECT_NEAR(g.factor(0.25, 0.9), kBandQuarter, kTol);
    EXPECT_NEAR(g.factor(0.6, 0.2), kBandTenth, kTol);
    EXPECT_NEAR(g.factor(1.0, 0.5), kBandHalf, kTol); // image border is still inside (closed)
}

TEST(GradientFactor, OutsideTheImageIsZero) {
    const AlphaGradient g = band();
    EXPECT_EQ(g.factor(1.01, 0.5), 0.0);
    EXPECT_EQ(g.factor(-0.01, 0.5), 0.0);
    // The band ignores Y inside the image, but outside it (beyond the crop) it is 0.
    EXPECT_EQ(g.factor(0.5, 1.2), 0.0);
    EXPECT_EQ(g.factor(0.5, -0.2), 0.0);
    EXPECT_EQ(g.factor(std::nan(""), 0.5), 0.0);
}

TEST(GradientFactor, XOffsetMovesThePeakToTheLeft) {
    AlphaGradient g = band();
    g.xOffset = 0.25; // X = 0.25 + s: the image centre X = ½ is reached at s = 0.25
    EXPECT_NEAR(g.factor(0.25, 0.5), 1.0, kTol);
    EXPECT_NEAR(g.factor(0.5, 0.5), kBandQuarter, kTol);
    EXPECT_NEAR(g.factor(0.0, 0.5), kBandQuarter, kTol);
    EXPECT_EQ(g.factor(0.8, 0.5), 0.0); // X = 1.05
}

TEST(GradientFactor, WidthStretchesTheCropWindow) {
    AlphaGradient g = band();
    g.width = 2.0; // X = −½ + 2s
    EXPECT_NEAR(g.factor(0.5, 0.5), 1.0, kTol);
    EXPECT_NEAR(g.factor(0.625, 0.5), kBandQuarter, kTol);
    EXPECT_NEAR(g.factor(0.75, 0.5), kBandHalf, kTol);
    EXPECT_EQ(g.factor(0.8, 0.5), 0.0);  // X = 1.1
    EXPECT_EQ(g.factor(0.2, 0.5), 0.0);  // X = −0.1
}

TEST(GradientFactor, HeightAndYOffsetCropTheBandVertically) {
    AlphaGradient g = band();
    g.height = 0.5;
    g.yOffset = 0.6; // Y = 0.6 + 0.25 + 0.5(1 − t): image rows run downward, t upward
    EXPECT_NEAR(g.factor(0.5, 0.8), 1.0, kTol);           // Y = 0.95
    EXPECT_NEAR(g.factor(0.75, 0.8), kBandQuarter, kTol); // band value unchanged by Y
    EXPECT_EQ(g.factor(0.5, 0.6), 0.0);                   // Y = 1.05: a positive offset keeps the top
    EXPECT_EQ(g.factor(0.5, 0.2), 0.0);                   // Y = 1.25 (was the visible end, mirrored)
}

TEST(GradientFactor, Rotation90SwapsTheBandAxis) {
    AlphaGradient g = band();
    g.rotationDeg = 90.0;
    EXPECT_NEAR(g.factor(0.75, 0.5), 1.0, kTol); // now constant along s
    EXPECT_NEAR(g.factor(0.1, 0.5), 1.0, kTol);
    EXPECT_NEAR(g.factor(0.5, 0.75), kBandQuarter, kTol); // and varying along t
    EXPECT_NEAR(g.factor(0.3, 0.6), kBandTenth, kTol);
}

TEST(GradientFactor, Rotation45TurnsTheBandClockwise) {
    // Qt's rotate(θ) on the reference's y-down image turns it clockwise on screen: the vertical
    // band at 45° runs from top left to bottom right.
    AlphaGradient g = band();
    g.rotationDeg = 45.0;
    const double d = 0.25 / std::sqrt(2.0);
    // The band now varies along (−1, 1)/√2 and is constant along (1, 1)/√2.
    EXPECT_NEAR(g.factor(0.5 + d, 0.5 + d), 1.0, 1e-9);
    EXPECT_NEAR(g.factor(0.5 - d, 0.5 - d), 1.0, 1e-9);
    EXPECT_NEAR(g.factor(0.5 - d, 0.5 + d), kBandQuarter, 1e-9);
    EXPECT_NEAR(g.factor(0.5 + d, 0.5 - d), kBandQuarter, 1e-9);
}

TEST(GradientFactor, RadialFallsOffInBothAxes) {
    const AlphaGradient g = radial();
    EXPECT_NEAR(g.factor(0.5, 0.5), 1.0, kTol);
    EXPECT_NEAR(g.factor(0.6, 0.5), kRadialTenth, kTol);
    EXPECT_NEAR(g.factor(0.5, 0.4), kRadialTenth, kTol);
    EXPECT_NEAR(g.factor(0.75, 0.75), kRadialQuarterDiag, kTol);
    EXPECT_EQ(g.factor(0.5, 1.01), 0.0);
}

TEST(GradientFactor, RadialHeightSqueezesY) {
    AlphaGradient g = radial();
    g.height = 0.5; // Y = 0.25 + 0.5(1 − t): t = 0.7 gives Y = 0.4
    EXPECT_NEAR(g.factor(0.5, 0.7), kRadialTenth, kTol);
    EXPECT_NEAR(g.factor(0.5, 1.0), std::exp(-0.0625 / (2 * 0.166 * 0.166)), kTol);
}

TEST(GradientValidate, AcceptsTheRangeEnds) {
    AlphaGradient g = band();
    for (double off : {-1.0, 1.0})
        for (double size : {0.1, 5.0})
            for (double rot : {0.0, 90.0}) {
                g.xOffset = g.yOffset = off;
                g.width = g.height = size;
                g.rotationDeg = rot;
                EXPECT_NO_THROW(g.validate());
            }
}

TEST(GradientValidate, RejectsEachParameterOutOfRange) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    struct Case {
        const char* name;
        void (*apply)(AlphaGradient&, double);
        double value;
    };
    const Case cases[] = {
        {"x offset", [](AlphaGradient& g, double v) { g.xOffset = v; }, 1.5},
        {"x offset", [](AlphaGradient& g, double v) { g.xOffset = v; }, -1.01},
        {"y offset", [](AlphaGradient& g, double v) { g.yOffset = v; }, 2.0},
        {"width", [](AlphaGradient& g, double v) { g.width = v; }, 0.05},
        {"width", [](AlphaGradient& g, double v) { g.width = v; }, 5.5},
        {"height", [](AlphaGradient& g, double v) { g.height = v; }, 0.0},
        {"rotation", [](AlphaGradient& g, double v) { g.rotationDeg = v; }, -1.0},
        {"rotation", [](AlphaGradient& g, double v) { g.rotationDeg = v; }, 91.0},
        {"width", [](AlphaGradient& g, double v) { g.width = v; }, nan},
    };
    for (const Case& c : cases) {
        AlphaGradient g = band();
        c.apply(g, c.value);
        try {
            g.validate();
            ADD_FAILURE() << c.name << " = " << c.value << " was accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
        }
    }
}

TEST(GradientRegion, UsesRegionLocalCoordinates) {
    TransferFunction tf;
    TfRegion r = tftest::rect({0.2, 0.1}, {0.6, 0.3}, {1.f, 0.f, 0.f, 0.5f});
    r.gradient = band();
    tf.addRegion(r);
    // s = (x − 0.2)/0.4, t = (y − 0.1)/0.2
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.4, 0.2}), 0.5, 1e-6);
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.5, 0.15}), 0.5 * kBandQuarter, 1e-6);
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.3, 0.29}), 0.5 * kBandQuarter, 1e-6);
    EXPECT_NEAR(tf.region(0).gradientFactor({0.44, 0.1}), kBandTenth, 1e-9);
}

TEST(GradientRegion, PolygonUsesItsBoundingBox) {
    TransferFunction tf;
    TfRegion r = tftest::lasso({{0.0, 0.0}, {0.8, 0.0}, {0.0, 0.4}}, {0.f, 1.f, 0.f, 1.f});
    r.gradient = band();
    tf.addRegion(r);
    // bounds [0, 0.8] × [0, 0.4]: x = 0.2 is s = 0.25
    EXPECT_NEAR(tf.region(0).gradientFactor({0.2, 0.1}), kBandQuarter, 1e-9);
    EXPECT_NEAR(tf.regionAlphaAt(0, {0.2, 0.1}), kBandQuarter, 1e-6);
}

TEST(GradientRegion, RejectedThroughTheTransferFunction) {
    TransferFunction tf;
    tf.addRegion(tftest::rect({0.1, 0.1}, {0.5, 0.5}));
    AlphaGradient g = band();
    g.width = 6.0;
    EXPECT_THROW(tf.setRegionGradient(0, g), std::invalid_argument);
    EXPECT_EQ(tf.region(0).gradient, AlphaGradient{});
    TfRegion r = tftest::rect({0.1, 0.1}, {0.5, 0.5});
    r.gradient = g;
    EXPECT_THROW(tf.addRegion(r), std::invalid_argument);
    EXPECT_EQ(tf.regionCount(), 1);
}

} // namespace
} // namespace mvr
