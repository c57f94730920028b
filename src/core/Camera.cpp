#include "core/Camera.h"

#include "core/Error.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/norm.hpp>

#include <algorithm>
#include <cmath>

namespace mvr {

glm::dmat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::dmat4 Camera::projection(double aspect) const {
    return glm::perspective(glm::radians(fovYDeg), aspect, nearPlane, farPlane);
}

Ray Camera::pixelRay(int px, int py, int width, int height) const {
    const glm::dvec3 f = glm::normalize(target - eye);
    const glm::dvec3 s = glm::normalize(glm::cross(f, up));
    const glm::dvec3 u = glm::cross(s, f);
    const double tanHalf = std::tan(glm::radians(fovYDeg) * 0.5);
    const double aspect = double(width) / double(height);
    // NDC of the pixel centre; row 0 is the top of the image.
    const double ndcX = (2.0 * (px + 0.5) / width) - 1.0;
    const double ndcY = 1.0 - (2.0 * (py + 0.5) / height);
    const glm::dvec3 dirCam = f + s * (ndcX * tanHalf * aspect) + u * (ndcY * tanHalf);
    const glm::dvec3 dir = glm::normalize(dirCam);
    // dirCam has unit length along f, so the near plane (distance `near` along f) is at t = near.
    return {eye + dirCam * nearPlane, dir};
}

void Camera::validate(const std::string& source) const {
    auto finite3 = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite3(eye)) throw InputError(source, "camera.eye", "finite coordinates");
    if (!finite3(target)) throw InputError(source, "camera.target", "finite coordinates");
    if (!finite3(up)) throw InputError(source, "camera.up", "finite coordinates");
    const glm::dvec3 f = target - eye;
    if (glm::length2(f) < 1e-18) throw InputError(source, "camera.target", "a target different from the eye");
    if (glm::length2(up) < 1e-18 || glm::length2(glm::cross(glm::normalize(f), glm::normalize(up))) < 1e-12)
        throw InputError(source, "camera.up", "an up vector not parallel to the view direction");
    if (!(std::isfinite(fovYDeg) && fovYDeg > 0.0 && fovYDeg < 180.0))
        throw InputError(source, "camera.fov_y_deg", "a field of view in (0, 180) degrees", std::to_string(fovYDeg));
    if (!(std::isfinite(nearPlane) && nearPlane > 0.0))
        throw InputError(source, "camera.near", "a positive near distance", std::to_string(nearPlane));
    if (!(std::isfinite(farPlane) && farPlane > nearPlane))
        throw InputError(source, "camera.far", "a far distance greater than near", std::to_string(farPlane));
}

TrackballCamera::TrackballCamera(const Camera& c)
    : fovYDeg(c.fovYDeg), nearPlane(c.nearPlane), farPlane(c.farPlane), centre_(c.target) {
    const glm::dvec3 back = c.eye - c.target; // R·(0,0,1)·distance
    distance_ = glm::length(back);
    const glm::dvec3 z = back / distance_;
    const glm::dvec3 x = glm::normalize(glm::cross(c.up, z));
    const glm::dvec3 y = glm::cross(z, x);
    rotation_ = glm::normalize(glm::quat_cast(glm::dmat3(x, y, z)));
}

void TrackballCamera::reset(const Volume& v, double aspect) {
    Camera c = Camera::framing(v, aspect);
    c.nearPlane = nearPlane;
    *this = TrackballCamera(c);
}

void TrackballCamera::reset(VolumeSize size, double aspect) {
    Camera c = Camera::framing(size, aspect);
    c.nearPlane = nearPlane;
    *this = TrackballCamera(c);
}

glm::dvec3 TrackballCamera::eye() const { return centre_ + rotation_ * glm::dvec3(0.0, 0.0, distance_); }
glm::dvec3 TrackballCamera::upVector() const { return rotation_ * glm::dvec3(0.0, 1.0, 0.0); }
glm::dvec3 TrackballCamera::leftVector() const { return rotation_ * glm::dvec3(-1.0, 0.0, 0.0); }

void TrackballCamera::rotate(double dx, double dy) {
    // Incremental rotations about the current up and left axes (no arcball projection), docs/decisions.md K1.
    rotation_ = glm::angleAxis(glm::radians(-kDegreesPerPixel * dx), upVector()) * rotation_;
    rotation_ = glm::angleAxis(glm::radians(kDegreesPerPixel * dy), leftVector()) * rotation_;
    rotation_ = glm::normalize(rotation_);
}

void TrackballCamera::pan(double dx, double dy, int viewportW, int viewportH) {
    const double w = std::max(viewportW, 1), h = std::max(viewportH, 1);
    centre_ += (kPanFactor * dx * distance_ / w) * leftVector() + (kPanFactor * dy * distance_ / h) * upVector();
}

void TrackballCamera::zoom(double angleDeltaY) {
    distance_ = std::max(kMinDistance, distance_ - kZoomPerUnit * angleDeltaY);
}

Camera TrackballCamera::camera() const {
    Camera c;
    c.eye = eye();
    c.target = centre_;
    c.up = upVector();
    c.fovYDeg = fovYDeg;
    c.nearPlane = nearPlane;
    c.farPlane = farPlane;
    return c;
}

} // namespace mvr
