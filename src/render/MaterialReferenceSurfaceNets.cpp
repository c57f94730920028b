// material-surfacenets' ray in the CPU oracle: shaders/modes/material_surfacenets.frag with
// common/surface_net.glsl and common/triangle_hit.glsl. The traversal is evaluated in float (as
// for material-mc), the triangle tests, normals, shading and compositing in double.
#include "render/MaterialReference.h"
#include "render/OracleTriangleHits.h"

#include "core/RayGeometry.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace mvr {

using namespace material;

namespace {

constexpr oracle_hits::TriangleTolerance kSnTriangle{1e-7, 1e-6}; // common/triangle_hit.glsl
constexpr double kMtMinT = 1e-5;
constexpr double kMtDuplicate = 1e-5;
constexpr int kSnMaxHits = 4;

glm::ivec3 clampCube(const SurfaceNet& net, const glm::ivec3& c) {
    return glm::clamp(c, glm::ivec3(-1), net.cells - 2);
}

struct Hit {
    double t;
    int edge, tri;
    bool high;
    glm::dvec2 uv;
};

} // namespace

glm::dvec4 MaterialReference::castSN(const FloatRay& r, const glm::dvec3& eye,
                                     std::vector<MaterialCrossing>* log) const {
    const glm::vec3 p0 = r.origin + r.tEnter * r.dir;
    const float len = r.tExit - r.tEnter;
    const glm::dvec3 dir(r.dir), p0d(p0);
    TwoStepCompositor s = compositor();
    auto vertex = [&](const glm::ivec3& c) { return glm::dvec3(net_.vertex(clampCube(net_, c))); };
    auto normalAt = [&](const glm::ivec3& cube, const Hit& h) {
        const int a = surfacenet::edgeAxis(h.edge);
        const auto ring = surfacenet::quadCubes(surfacenet::edgeLowVoxel(cube, h.edge), a);
        const glm::ivec3 c0 = ring[0], c1 = ring[std::size_t(1 + h.tri)], c2 = ring[std::size_t(2 + h.tri)];
        glm::dvec3 n = (1.0 - h.uv.x - h.uv.y) * glm::dvec3(net_.normal(clampCube(net_, c0))) +
                       h.uv.x * glm::dvec3(net_.normal(clampCube(net_, c1))) +
                       h.uv.y * glm::dvec3(net_.normal(clampCube(net_, c2)));
        const double l = glm::length(n);
        if (l > 1e-6) {
            n /= l;
        } else {
            const glm::dvec3 q0 = vertex(c0);
            n = glm::cross(vertex(c1) - q0, vertex(c2) - q0);
            const double g = glm::length(n);
            n = g > 1e-12 ? n / g : -dir;
        }
        return glm::dot(n, dir) > 0.0 ? -n : n;
    };

    Dda v;
    v.init(p0, r.dir, len, 0.f);
    const int mEntry = voxelMaterial(v.cell);
    s.begin(r.tEnter <= 0.f ? mEntry : 0);
    if (mEntry != s.cur) {
        const glm::dvec3 n = entryNormal(r);
        if (log) log->push_back({s.cur, mEntry, p0d, n});
        glm::dvec4 c = s.color(s.cur, mEntry);
        if (s.wantsShading(c)) c = glm::dvec4(phongHeadlight(glm::dvec3(c), p0d, n, eye, kPhongSmooth), c.a);
        s.cross(mEntry, c);
    }

    Dda d;
    d.init(p0, r.dir, len, 0.5f);
    double tLast = 0.0;
    const int guard = size_.x + size_.y + size_.z + 8;
    for (int it = 0; it < guard && !s.done(); ++it) {
        const float tStart = d.t;
        const float tEnd = d.segmentEnd();
        const glm::ivec3 cube = d.cell;
        const int pattern = net_.pattern(clampCube(net_, cube));
        if (pattern != 0) {
            const glm::dvec3 a(p0 + tStart * r.dir);
            const double segLen = double(tEnd - tStart);
            oracle_hits::SortedHits<Hit, kSnMaxHits> hits;
            for (int k = 0; k < 12; ++k) {
                if (!(pattern >> k & 1)) continue;
                const auto ring = surfacenet::quadCubes(surfacenet::edgeLowVoxel(cube, k), surfacenet::edgeAxis(k));
                glm::dvec3 q[4];
                for (int j = 0; j < 4; ++j) q[j] = vertex(ring[std::size_t(j)]);
                for (int tri = 0; tri < 2; ++tri) {
                    glm::dvec3 bary(0.0);
                    const double t = oracle_hits::triangleHit(a, dir, q[0], q[1 + tri], q[2 + tri], kSnTriangle, bary);
                    if (!(t > kMtMinT && t <= segLen)) continue;
                    hits.insert(Hit{t, k, tri, bary.z < 0.0, {bary.x, bary.y}}, kMtDuplicate);
                }
            }
            for (int h = 0; h < hits.count; ++h) {
                const Hit& hit = hits.hit[h];
                const auto pair = surfacenet::faceMaterials(materials_, scene_.volume->size(), cube, hit.edge);
                const int far = hit.high ? pair[1] : pair[0];
                if (far == s.cur) continue;
                const double th = double(tStart) + hit.t;
                s.interiorOver(th - tLast);
                tLast = th;
                glm::dvec4 c = s.color(s.cur, far);
                const glm::dvec3 pos = p0d + th * dir;
                if (s.wantsShading(c) || log) {
                    const glm::dvec3 n = normalAt(cube, hit);
                    if (log) log->push_back({s.cur, far, pos, n});
                    if (s.wantsShading(c)) c = glm::dvec4(phongHeadlight(glm::dvec3(c), pos, n, eye, kPhongSmooth), c.a);
                }
                s.cross(far, c);
                if (s.done()) break;
            }
        }
        if (s.done()) break;
        s.interiorOver(double(tEnd) - tLast);
        tLast = tEnd;
        if (tEnd >= len) break;
        d.advance();
    }
    return s.acc;
}

} // namespace mvr
