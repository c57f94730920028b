// Ray–triangle intersection (Möller–Trumbore) of the surface modes (material-mc,
// material-surfacenets); mirrored by render/MaterialReference.cpp and
// render/MaterialReferenceSurfaceNets.cpp.
const float kMtParallel = 1e-4;  // |det| below this: the segment is parallel to the triangle (material-mc)
const float kMtBaryEps = 1e-6;   // barycentric slack, so a ray through a shared edge is not lost

// Distance along dir from o to the triangle (v0, v1, v2), or −1; bary = (u, v, det): the hit is
// (1 − u − v)·v0 + u·v1 + v·v2, and det < 0 when dir points to the side cross(v1 − v0, v2 − v0)
// points to. |det| < parallelEps counts as parallel.
float triangleHitBary(vec3 o, vec3 dir, vec3 v0, vec3 v1, vec3 v2, float parallelEps, out vec3 bary) {
    bary = vec3(0.0);
    vec3 e1 = v1 - v0;
    vec3 e2 = v2 - v0;
    vec3 pv = cross(dir, e2);
    float det = dot(e1, pv);
    if (abs(det) < parallelEps) return -1.0;
    float inv = 1.0 / det;
    vec3 tv = o - v0;
    float u = dot(tv, pv) * inv;
    if (u < -kMtBaryEps || u > 1.0 + kMtBaryEps) return -1.0;
    vec3 qv = cross(tv, e1);
    float v = dot(dir, qv) * inv;
    if (v < -kMtBaryEps || u + v > 1.0 + kMtBaryEps) return -1.0;
    bary = vec3(u, v, det);
    return dot(e2, qv) * inv;
}

// material-mc's form: the distance only.
float triangleHit(vec3 o, vec3 dir, vec3 v0, vec3 v1, vec3 v2) {
    vec3 bary;
    return triangleHitBary(o, dir, v0, v1, v2, kMtParallel, bary);
}
