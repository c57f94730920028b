#pragma once
// Optional alpha ramp of a TF region (docs/decisions.md K3), evaluated analytically instead of by
// cropping a 2000² image. With region-local coordinates (s, t) ∈ [0,1]² (s along x, t along y,
// t = 0 at the region's bottom), the reference crops its gradient image (rows downward, Qt) and
// draws the crop's first row at the region's top, so without rotation
//   X = xOffset + (1 − width)/2 + s·width,   Y = yOffset + (1 − height)/2 + (1 − t)·height
// (a positive y offset moves the peak up, as in the reference); a rotation turns the gradient
// clockwise as seen in the plot (QTransform::rotate on the y-down image). mvr rotates about the
// region centre and keeps the gradient's scale — the reference stretched the rotated image's
// bounding box over the region, shrinking the gradient by up to √2 at 45° (not reproduced).
// Outside [0,1]² of the image the gradient is 0.
//   Band:   g = exp(−(X − ½)² / (2σ²)), σ = 0.117   (varies along X only)
//   Radial: g = exp(−((X − ½)² + (Y − ½)²) / (2σ²)), σ = 0.166
// The region's alpha is multiplied by g.
namespace mvr {

enum class GradientType { Band, Radial };

struct AlphaGradient {
    static constexpr double kBandSigma = 0.117;
    static constexpr double kRadialSigma = 0.166;

    bool enabled = false;
    GradientType type = GradientType::Band;
    double xOffset = 0.0;     // [-1, 1]
    double yOffset = 0.0;     // [-1, 1]
    double width = 1.0;       // [0.1, 5]
    double height = 1.0;      // [0.1, 5]
    double rotationDeg = 0.0; // [0, 90]

    // Multiplier in [0,1] at region-local (s, t); 1 when disabled.
    double factor(double s, double t) const;
    // Throws std::invalid_argument naming the first parameter outside its range (or not finite).
    // Checked even while disabled, so a stored gradient is always valid once switched on.
    void validate() const;
    bool operator==(const AlphaGradient&) const = default;
};

} // namespace mvr
