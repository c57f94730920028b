#pragma once
// The ray–triangle part of the material oracles (MaterialReference.cpp for material-mc,
// MaterialReferenceSurfaceNets.cpp for material-surfacenets), in double: the Möller–Trumbore test
// as shaders/common/triangle_hit.glsl and material_mc.frag do it, and the few hits of one cube kept
// in ray order without near-duplicates (a ray through a shared triangle edge hits both triangles).
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>

namespace mvr::oracle_hits {

struct TriangleTolerance {
    double parallel; // |det| below this: the ray runs parallel to the triangle, no hit
    double bary;     // barycentric slack at the triangle's edges
};

// t along `dir` from `o` (dir not normalised: t in its units), or −1 when the ray misses;
// bary = (u, v, det) of the hit.
inline double triangleHit(const glm::dvec3& o, const glm::dvec3& dir, const glm::dvec3& v0, const glm::dvec3& v1,
                          const glm::dvec3& v2, TriangleTolerance tol, glm::dvec3& bary) {
    const glm::dvec3 e1 = v1 - v0, e2 = v2 - v0;
    const glm::dvec3 pv = glm::cross(dir, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < tol.parallel) return -1.0;
    const double inv = 1.0 / det;
    const glm::dvec3 tv = o - v0;
    const double u = glm::dot(tv, pv) * inv;
    if (u < -tol.bary || u > 1.0 + tol.bary) return -1.0;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(dir, qv) * inv;
    if (v < -tol.bary || u + v > 1.0 + tol.bary) return -1.0;
    bary = {u, v, det};
    return glm::dot(e2, qv) * inv;
}

// The first N hits of a cube in increasing t (Hit has a double `t`); a hit within `duplicate` of
// one already kept is dropped, a hit beyond the N-th is dropped, as the shaders' fixed arrays do.
template <class Hit, int N>
struct SortedHits {
    Hit hit[N]{};
    int count = 0;

    bool nearKept(double t, double duplicate) const {
        bool dup = false;
        for (int h = 0; h < count; ++h) dup = dup || std::abs(hit[h].t - t) < duplicate;
        return dup;
    }
    // Returns false when h is a near-duplicate (and nothing changes).
    bool insert(const Hit& h, double duplicate) {
        if (nearKept(h.t, duplicate)) return false;
        int pos = count;
        while (pos > 0 && hit[pos - 1].t > h.t) {
            if (pos < N) hit[pos] = hit[pos - 1];
            --pos;
        }
        if (pos < N) {
            hit[pos] = h;
            count = std::min(count + 1, N);
        }
        return true;
    }
};

} // namespace mvr::oracle_hits
