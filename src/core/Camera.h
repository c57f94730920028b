#pragma once
// Cameras in world space = voxel units (voxel i spans [i, i+1]).
//  * Camera: the explicit look-at form stored in scenes and consumed by the renderer.
//  * TrackballCamera: the reference plugin's trackball (docs/decisions.md K1: rotate, pan, zoom),
//    convertible to Camera.
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/Volume.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mvr {

struct Ray {
    glm::dvec3 origin;
    glm::dvec3 direction; // unit length
};

// Where a view looks from, as the render regression cases' orbit: azimuth about +y from +z
// towards +x, elevation towards +y, in degrees (elevation in [-90, 90]).
struct ViewAngles {
    double azimuthDeg = 35.0, elevationDeg = 25.0; // the three-quarter view ("iso")
    bool operator==(const ViewAngles&) const = default;
};

// The named views of `mvr render --view` and mvr-studio's View menu. ±x/±y/±z put the eye on
// that side of the volume (+x: on the +x side, looking along −x); iso is ViewAngles{}.
enum class ViewPreset { Iso, PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };
inline constexpr ViewPreset kViewPresets[] = {ViewPreset::Iso,    ViewPreset::PlusX,  ViewPreset::MinusX,
                                              ViewPreset::PlusY,  ViewPreset::MinusY, ViewPreset::PlusZ,
                                              ViewPreset::MinusZ};
ViewAngles viewPresetAngles(ViewPreset p);
std::string_view viewPresetName(ViewPreset p);       // "iso", "+x", …
std::optional<ViewPreset> parseViewPreset(std::string_view s);
std::string viewPresetChoices();                      // "iso|+x|-x|+y|-y|+z|-z"

// The points a view must keep in sight (world space = voxel units): the corners of every voxel
// that is drawn, reduced to those that can lie on the silhouette (per row of voxels along x the
// first and the last unmasked one; without a mask the 8 corners of the box). The renderer draws
// voxel i on [i, i+1] whatever the volume's spacing (Volume.h: spacing is metadata), so this box
// is the one on screen. Empty when every voxel is masked.
std::vector<glm::dvec3> framingPoints(const Volume& v);
std::vector<glm::dvec3> framingPoints(VolumeSize size); // the whole box

struct Camera {
    glm::dvec3 eye{0.0, 0.0, 100.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovYDeg = 45.0;
    double nearPlane = 0.1;
    double farPlane = 20000.0;

    // Share of the image side the fitted points may span (a margin of 5 % on each side).
    static constexpr double kFitFill = 0.9;

    // The default view of a volume (Scene::effectiveCamera without a scene camera): the
    // three-quarter view fitted to what is drawn (framingPoints) for an image of width/height
    // `aspect`. Falls back to the whole box when every voxel is masked.
    static Camera framing(const Volume& v, double aspect = 1.0);
    static Camera framing(VolumeSize size, double aspect = 1.0); // the whole box
    // A view from `angles` at the points: aimed at the centre of their bounding box (shifted in the
    // image plane so that their projection is centred) and at the smallest distance at which all
    // of them lie within kFitFill of the image, then that distance divided by `zoom` (> 0).
    static Camera fitted(const std::vector<glm::dvec3>& points, ViewAngles angles, double aspect,
                         double zoom = 1.0, double fovYDeg = 45.0);
    // This camera's view direction and up, refitted to the points (the "fit" of mvr-studio).
    Camera refitted(const std::vector<glm::dvec3>& points, double aspect) const;

    glm::dmat4 view() const;
    glm::dmat4 projection(double aspect) const;
    // Ray through the centre of pixel (px, py) of a width×height image, row 0 = top.
    // The origin lies on the near plane, so geometry in front of the near plane is clipped.
    Ray pixelRay(int px, int py, int width, int height) const;

    // Throws InputError (field named) if eye == target, up is parallel to the view direction,
    // or fov/near/far are not finite with 0 < fov < 180, 0 < near < far.
    void validate(const std::string& source = "<camera>") const;
    bool operator==(const Camera&) const = default;
};

class TrackballCamera {
public:
    static constexpr double kDegreesPerPixel = 0.5;
    static constexpr double kPanFactor = 0.1;
    static constexpr double kZoomPerUnit = 0.1;  // wheel angleDelta units (120 per notch)
    static constexpr double kMinDistance = 1.0;

    TrackballCamera() = default;
    explicit TrackballCamera(const Camera& c); // recovers centre, distance and rotation

    // The default view (Camera::framing) of the volume for a viewport of width/height `aspect`.
    void reset(const Volume& v, double aspect = 1.0);
    void reset(VolumeSize size, double aspect = 1.0); // of the whole box
    void rotate(double dxPixels, double dyPixels);
    void pan(double dxPixels, double dyPixels, int viewportW, int viewportH);
    void zoom(double angleDeltaY);

    Camera camera() const;
    double distance() const { return distance_; }
    const glm::dvec3& centre() const { return centre_; }
    const glm::dquat& rotation() const { return rotation_; }
    double fovYDeg = 45.0, nearPlane = 0.1, farPlane = 20000.0;

private:
    glm::dvec3 eye() const;
    glm::dvec3 upVector() const;
    glm::dvec3 leftVector() const;

    double distance_ = 100.0;
    glm::dquat rotation_{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 centre_{0.0};
};

} // namespace mvr
