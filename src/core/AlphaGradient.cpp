#include "core/AlphaGradient.h"

#include "core/TfDetail.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mvr {

namespace {

void requireRange(const char* name, double v, double lo, double hi) {
    if (std::isfinite(v) && v >= lo && v <= hi) return;
    std::ostringstream msg;
    msg << "alpha gradient: " << name << " must be in [" << lo << ", " << hi << "], got " << v;
    throw std::invalid_argument(msg.str());
}

} // namespace

void AlphaGradient::validate() const {
    if (type != GradientType::Band && type != GradientType::Radial)
        throw std::invalid_argument("alpha gradient: type must be band or radial");
    requireRange("x offset", xOffset, -1.0, 1.0);
    requireRange("y offset", yOffset, -1.0, 1.0);
    requireRange("width", width, 0.1, 5.0);
    requireRange("height", height, 0.1, 5.0);
    requireRange("rotation (degrees)", rotationDeg, 0.0, 90.0);
}

double AlphaGradient::factor(double s, double t) const { return detail::GradientEval(*this)(s, t); }

namespace detail {

GradientEval::GradientEval(const AlphaGradient& g) : g_(g) {
    // The end points of the slider range are exact, so a 90° band varies along t alone instead
    // of picking up a cos(π/2) ≈ 6e-17 dependence on s.
    if (g.rotationDeg == 0.0) return;
    if (g.rotationDeg == 90.0) {
        cos_ = 0.0;
        sin_ = 1.0;
        return;
    }
    const double rad = g.rotationDeg * std::numbers::pi / 180.0;
    cos_ = std::cos(rad);
    sin_ = std::sin(rad);
}

double GradientEval::operator()(double s, double t) const {
    if (!g_.enabled) return 1.0;
    // The reference's gradient image has its rows downward (Qt): region-local t up becomes image
    // row 1 − t, and QTransform::rotate(θ) on that y-down image turns it clockwise on screen.
    // Sampling the rotated image = rotating the sample point back, in the image's frame.
    const double ds = s - 0.5, dt = t - 0.5;
    const double rs = 0.5 + cos_ * ds - sin_ * dt;
    const double rt = 0.5 - sin_ * ds - cos_ * dt;
    const double x = g_.xOffset + (1.0 - g_.width) / 2.0 + rs * g_.width;
    const double y = g_.yOffset + (1.0 - g_.height) / 2.0 + rt * g_.height;
    if (!(x >= 0.0 && x <= 1.0 && y >= 0.0 && y <= 1.0)) return 0.0; // also catches NaN
    const double dx = x - 0.5, dy = y - 0.5;
    if (g_.type == GradientType::Radial) {
        constexpr double s2 = AlphaGradient::kRadialSigma * AlphaGradient::kRadialSigma;
        return std::exp(-(dx * dx + dy * dy) / (2.0 * s2));
    }
    constexpr double s2 = AlphaGradient::kBandSigma * AlphaGradient::kBandSigma;
    return std::exp(-(dx * dx) / (2.0 * s2));
}

} // namespace detail

} // namespace mvr
