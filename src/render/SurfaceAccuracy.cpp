#include "render/SurfaceAccuracy.h"

#include "render/MaterialReference.h"
#include "render/ReferenceRenderer.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mvr {

namespace {

// Whether the pixel's ray (the shaders' ray set-up) meets the sphere in front of its origin.
bool raySphere(const Camera& cam, int px, int py, int w, int h, const glm::dvec3& c, double r) {
    const FloatRay ray = shaderRay(cam, c - r, c + r, 1.f, px, py, w, h);
    if (ray.samples == 0) return false;
    const glm::dvec3 o(ray.origin), d = glm::normalize(glm::dvec3(ray.dir));
    const glm::dvec3 oc = o - c;
    const double b = glm::dot(oc, d);
    const double disc = b * b - (glm::dot(oc, oc) - r * r);
    return disc > 0.0 && -b + std::sqrt(disc) > 0.0;
}

} // namespace

SurfaceAccuracy sphereSurfaceAccuracy(const Scene& scene, const Camera& camera, int width, int height,
                                      const glm::dvec3& centre, double radius) {
    const MaterialReference oracle(scene);
    (void)oracle.crossings(camera, 0, 0, 1, 1); // the mode check, before the threads start
    const int n = width * height;
    std::vector<double> dist(std::size_t(n), -1.0), angle(std::size_t(n), 0.0);
    std::vector<char> meets(std::size_t(n), 0);
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < n; ++i) {
        const int px = i % width, py = i / width;
        if (!raySphere(camera, px, py, width, height, centre, radius)) continue;
        meets[std::size_t(i)] = 1;
        for (const MaterialCrossing& c : oracle.crossings(camera, px, py, width, height)) {
            if (c.from != 0 || c.to == 0) continue;
            const glm::dvec3 radial = c.pos - centre;
            const double l = glm::length(radial);
            dist[std::size_t(i)] = std::abs(l - radius);
            const double cosA = l > 0.0 ? std::clamp(glm::dot(c.normal, radial / l), -1.0, 1.0) : 1.0;
            angle[std::size_t(i)] = std::acos(cosA) * 180.0 / 3.14159265358979323846;
            break;
        }
    }
    SurfaceAccuracy a;
    double sd = 0.0, sa = 0.0;
    for (int i = 0; i < n; ++i) {
        a.rays += meets[std::size_t(i)];
        if (!meets[std::size_t(i)] || dist[std::size_t(i)] < 0.0) continue;
        ++a.hits;
        sd += dist[std::size_t(i)];
        sa += angle[std::size_t(i)];
        a.maxDistance = std::max(a.maxDistance, dist[std::size_t(i)]);
    }
    if (a.hits > 0) {
        a.meanDistance = sd / double(a.hits);
        a.meanAngleDeg = sa / double(a.hits);
    }
    return a;
}

} // namespace mvr
