#pragma once
// Lines drawn over a rendered image, never into the volume rendering: the orientation triad, the
// volume's bounding box and the outline of a clip plane. Computed here in pixel coordinates from
// the Camera (the projection of Camera::pixelRay: x right, y down, pixel i spans [i, i+1]), so
// mvr-studio's view (a QPainter over the frame, ui/ViewOverlayWidget.h) and `mvr render`
// (drawSegments on the read-back image) draw the same lines. The box and the clip outline are
// drawn on top of the image (not hidden by the volume in front of them).
#include "core/Camera.h"
#include "core/RenderSettings.h"
#include "core/Volume.h"
#include "core/io/Png.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace mvr {

using OverlayRgb = std::array<std::uint8_t, 3>;

// Line colours (sRGB bytes). The axes are x red, y green, z blue.
inline constexpr OverlayRgb kAxisColors[3] = {{{235, 50, 50}}, {{50, 215, 50}}, {{70, 110, 255}}};
inline constexpr OverlayRgb kBoxColor = {{255, 190, 0}};
inline constexpr OverlayRgb kClipOutlineColor = {{0, 230, 230}};

struct OverlaySegment {
    glm::dvec2 a, b; // pixel coordinates (x right, y down)
    OverlayRgb color;
};

// The axes triad: its origin lies kTriadMargin + kTriadLength pixels from the left and bottom
// edges; each axis is at most kTriadLength long (shorter by the cosine of its angle to the screen).
inline constexpr double kTriadLength = 36.0, kTriadMargin = 14.0;
// Width of every overlay line in pixels.
inline constexpr double kOverlayLineWidth = 2.0;

// Where the world point p appears in a width×height image (the inverse of Camera::pixelRay), or
// nothing for a point on or behind the eye plane.
std::optional<glm::dvec2> projectToPixel(const Camera& c, const glm::dvec3& p, int width, int height);

// The 12 edges of the box [lo, hi] (world = voxel units), cut at the near plane.
std::vector<OverlaySegment> boxSegments(const Camera& c, const glm::dvec3& lo, const glm::dvec3& hi, int width,
                                        int height, OverlayRgb color = kBoxColor);

// The triad's three axes: each the screen direction of world x, y, z at the camera's target (the
// camera's rotation; the perspective at the centre of the image), from the triad's origin.
std::vector<OverlaySegment> axesSegments(const Camera& c, int width, int height);
glm::dvec2 triadOrigin(int width, int height);

// One face of the clip box: the plane axis = clip_min[axis] (max = false) or clip_max[axis]
// (max = true), as the rectangle it cuts from the clip box.
struct ClipFace {
    int axis = 0;
    bool max = false;
    bool operator==(const ClipFace&) const = default;
};
std::vector<OverlaySegment> clipFaceSegments(const Camera& c, VolumeSize size, const RenderSettings& s,
                                             ClipFace face, int width, int height);
// The faces whose plane differs between two settings (clip_min/clip_max component by component).
std::vector<ClipFace> changedClipFaces(const RenderSettings& before, const RenderSettings& after);

// What the settings ask for (show_axes, show_bbox) plus the outlines of `clipFaces`.
std::vector<OverlaySegment> viewOverlaySegments(const Camera& c, VolumeSize size, const RenderSettings& s,
                                                const std::vector<ClipFace>& clipFaces, int width, int height);

// Draws the segments into the image (opaque, kOverlayLineWidth wide, no anti-aliasing): a pixel is
// covered when its centre lies within half the width of the segment.
void drawSegments(io::Image8& img, const std::vector<OverlaySegment>& segments);

} // namespace mvr
