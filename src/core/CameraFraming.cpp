// The default view of a volume and its view presets (Camera.h): a perspective fit of the drawn
// voxels' silhouette points to the image.
#include "core/Camera.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mvr {

namespace {

struct PresetRow {
    ViewPreset preset;
    const char* name;
    ViewAngles angles;
};
constexpr PresetRow kRows[] = {
    {ViewPreset::Iso, "iso", {35.0, 25.0}},    {ViewPreset::PlusX, "+x", {90.0, 0.0}},
    {ViewPreset::MinusX, "-x", {-90.0, 0.0}},  {ViewPreset::PlusY, "+y", {0.0, 90.0}},
    {ViewPreset::MinusY, "-y", {0.0, -90.0}},  {ViewPreset::PlusZ, "+z", {0.0, 0.0}},
    {ViewPreset::MinusZ, "-z", {180.0, 0.0}},
};

// Unit vector from the target towards the eye, and the image's up, for the angles. At the poles
// the up is the limit of the projected +y (continuous in the elevation).
void orbitBasis(ViewAngles a, glm::dvec3& back, glm::dvec3& up) {
    const double az = glm::radians(a.azimuthDeg), el = glm::radians(std::clamp(a.elevationDeg, -90.0, 90.0));
    back = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    const glm::dvec3 horizontal(std::sin(az), 0.0, std::cos(az));
    up = std::abs(a.elevationDeg) >= 89.999 ? -std::copysign(1.0, a.elevationDeg) * horizontal : glm::dvec3(0, 1, 0);
}

// Eye and target for view direction f (unit, eye → target) with up u so that every point lies
// within fill·(image half-extent) of the centre.
void fit(const std::vector<glm::dvec3>& pts, const glm::dvec3& f, const glm::dvec3& upHint, double aspect,
         double fovYDeg, Camera& c) {
    const glm::dvec3 s = glm::normalize(glm::cross(f, upHint));
    const glm::dvec3 u = glm::cross(s, f);
    const double tanY = std::tan(glm::radians(fovYDeg) * 0.5) * Camera::kFitFill;
    const double tanX = tanY * std::max(aspect, 1e-6);
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    for (const auto& p : pts) lo = glm::min(lo, p), hi = glm::max(hi, p);
    glm::dvec3 target = 0.5 * (lo + hi);
    double dist = 1.0;
    // The distance at which the points fit symmetrically about the target, then the target moved
    // in the image plane to the middle of their projection; a few rounds converge.
    for (int round = 0; round < 4; ++round) {
        dist = 0.0;
        double nearest = std::numeric_limits<double>::max();
        for (const auto& p : pts) {
            const glm::dvec3 d = p - target;
            const double x = glm::dot(d, s), y = glm::dot(d, u), z = glm::dot(d, f);
            dist = std::max({dist, std::abs(x) / tanX - z, std::abs(y) / tanY - z});
            nearest = std::min(nearest, z);
        }
        dist = std::max(dist, c.nearPlane * 2.0 - nearest); // every point in front of the near plane
        double xMin = 1e300, xMax = -1e300, yMin = 1e300, yMax = -1e300;
        for (const auto& p : pts) {
            const glm::dvec3 d = p - target;
            const double depth = dist + glm::dot(d, f);
            const double x = glm::dot(d, s) / depth, y = glm::dot(d, u) / depth;
            xMin = std::min(xMin, x), xMax = std::max(xMax, x), yMin = std::min(yMin, y), yMax = std::max(yMax, y);
        }
        const double mx = 0.5 * (xMin + xMax), my = 0.5 * (yMin + yMax);
        if (std::abs(mx) < 1e-9 * tanX && std::abs(my) < 1e-9 * tanY) break;
        target += dist * (mx * s + my * u); // the ray through the projection's middle, at the target's depth
    }
    c.target = target;
    c.eye = target - f * dist;
    c.up = u;
}

} // namespace

ViewAngles viewPresetAngles(ViewPreset p) {
    for (const auto& r : kRows)
        if (r.preset == p) return r.angles;
    return {};
}

std::string_view viewPresetName(ViewPreset p) {
    for (const auto& r : kRows)
        if (r.preset == p) return r.name;
    return "?";
}

std::optional<ViewPreset> parseViewPreset(std::string_view s) {
    for (const auto& r : kRows)
        if (s == r.name) return r.preset;
    return std::nullopt;
}

std::string viewPresetChoices() {
    std::string out;
    for (const auto& r : kRows) out += (out.empty() ? "" : "|") + std::string(r.name);
    return out;
}

std::vector<glm::dvec3> framingPoints(VolumeSize size) {
    const glm::dvec3 hi(std::max(size.x, 1), std::max(size.y, 1), std::max(size.z, 1));
    std::vector<glm::dvec3> out;
    for (int k = 0; k < 8; ++k) out.emplace_back(k & 1 ? hi.x : 0.0, k & 2 ? hi.y : 0.0, k & 4 ? hi.z : 0.0);
    return out;
}

std::vector<glm::dvec3> framingPoints(const Volume& v) {
    if (!v.hasMask() || v.maskedCount() == 0) return framingPoints(v.size());
    // The convex hull of a union of unit cubes is that of the first and last cube of each x row.
    std::vector<glm::dvec3> out;
    const VolumeSize n = v.size();
    for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y) {
            const std::int64_t row = v.index(0, y, z);
            int first = -1, last = -1;
            for (int x = 0; x < n.x; ++x)
                if (!v.masked(row + x)) {
                    if (first < 0) first = x;
                    last = x;
                }
            if (first < 0) continue;
            for (int k = 0; k < 4; ++k) {
                const double yy = y + (k & 1), zz = z + (k >> 1);
                out.emplace_back(double(first), yy, zz);
                out.emplace_back(double(last + 1), yy, zz);
            }
        }
    return out;
}

Camera Camera::fitted(const std::vector<glm::dvec3>& points, ViewAngles angles, double aspect, double zoom,
                      double fovYDeg) {
    glm::dvec3 back, up;
    orbitBasis(angles, back, up);
    Camera c;
    c.fovYDeg = fovYDeg;
    if (points.empty()) return c;
    fit(points, -back, up, aspect, fovYDeg, c);
    if (zoom > 0.0 && zoom != 1.0) c.eye = c.target + (c.eye - c.target) / zoom;
    c.farPlane = std::max(c.farPlane, 4.0 * glm::length(c.eye - c.target) + 1.0);
    return c;
}

Camera Camera::refitted(const std::vector<glm::dvec3>& points, double aspect) const {
    Camera c = *this;
    if (points.empty()) return c;
    fit(points, glm::normalize(target - eye), up, aspect, fovYDeg, c);
    c.farPlane = std::max(farPlane, 4.0 * glm::length(c.eye - c.target) + 1.0);
    return c;
}

Camera Camera::framing(VolumeSize size, double aspect) { return fitted(framingPoints(size), {}, aspect); }

Camera Camera::framing(const Volume& v, double aspect) {
    std::vector<glm::dvec3> pts = framingPoints(v);
    if (pts.empty()) pts = framingPoints(v.size());
    return fitted(pts, {}, aspect);
}

} // namespace mvr
