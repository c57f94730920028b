#pragma once
// Cameras in world space = voxel units (voxel i spans [i, i+1]).
//  * Camera: the explicit look-at form stored in scenes and consumed by the renderer.
//  * TrackballCamera: the reference plugin's trackball (docs/decisions.md K1: rotate, pan, zoom),
//    convertible to Camera.
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/Volume.h"

namespace mvr {

struct Ray {
    glm::dvec3 origin;
    glm::dvec3 direction; // unit length
};

struct Camera {
    glm::dvec3 eye{0.0, 0.0, 100.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fovYDeg = 45.0;
    double nearPlane = 0.1;
    double farPlane = 20000.0;

    // Default view of a volume: looking at its centre from +z at distance 2·max extent.
    static Camera framing(VolumeSize size);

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

    // Reset on load: centre = volume centre, distance = 2·W, no rotation.
    void reset(VolumeSize size);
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
