// Mode `material-surfacenets`: the pre-extracted multi-material SurfaceNets surface
// (core/derived/SurfaceNets.h, common/surface_net.glsl) raycast inside the two-step pipeline. A DDA
// over the dual grid (the cubes of material-mc) skips every cube whose pattern is 0 (it holds no
// vertex, so no part of any quad); in a surface cube the quads of its crossed edges — the only
// quads that can reach into the cube — are intersected with the cube's segment (each quad as its
// two fixed triangles; hits within kMtMinT of the entry belong to the previous cube, hits closer
// than kMtDuplicate are one crossing, the kSnMaxHits nearest are kept, sorted). At a hit the ray
// takes the material on the far side of the quad (the edge end the ray moves towards, from the
// side of the triangle); nothing happens when that is already its material. Between events the
// current material's interior is composited, at each event the interface once, shaded 0.1 / 1.0 /
// 64 with the vertex normals interpolated over the triangle (the triangle's own normal where they
// cancel), facing the viewer. Entry, clip faces and ERT as in material-mc: the ray starts in air
// (or its first voxel's material inside the box) and crosses into the entry voxel's material at
// the entry point with the entry face's normal. Mirrored by render/MaterialReferenceSurfaceNets.cpp.
#include "common/ray_setup.glsl"
#include "common/two_step.glsl"
#include "common/dda.glsl"
#include "common/triangle_hit.glsl"
#include "common/surface_net.glsl"

out vec4 fragColor;

const float kSnParallel = 1e-7;  // |det| below this: parallel (smoothed triangles can be small)
const float kMtMinT = 1e-5;      // hits within this of the cube entry belong to the previous cube
const float kMtDuplicate = 1e-5; // hits closer than this are one crossing (a shared edge)
const int kSnMaxHits = 4;

void crossInto(inout TwoStep s, int to, vec3 pos, vec3 n) {
    vec4 c = transitionColor(s.cur, to);
    if (twoStepWantsShading(c)) c.rgb = phongHeadlight(c.rgb, pos, n, kPhongSmooth);
    twoStepCross(s, to, c);
}

// The shading normal at barycentrics uv of triangle tri of edge k's quad (cube `cube`).
vec3 snShadingNormal(ivec3 cube, int k, int tri, vec2 uv, vec3 dir) {
    int a = k >> 2;
    ivec3 v = snEdgeLowVoxel(cube, k);
    ivec3 ring = snTriangleRing(tri);
    ivec3 c0 = snRingCube(v, a, ring.x), c1 = snRingCube(v, a, ring.y), c2 = snRingCube(v, a, ring.z);
    vec3 n = (1.0 - uv.x - uv.y) * snNormal(c0) + uv.x * snNormal(c1) + uv.y * snNormal(c2);
    float l = length(n);
    if (l > 1e-6) {
        n /= l;
    } else {
        vec3 q0 = snVertex(c0);
        n = cross(snVertex(c1) - q0, snVertex(c2) - q0);
        float g = length(n);
        n = g > 1e-12 ? n / g : -dir;
    }
    return dot(n, dir) > 0.0 ? -n : n;
}

void main() {
    RayInfo r;
    if (!setupRay(gl_FragCoord.xy, r)) {
        fragColor = finishPixel(vec4(0.0));
        return;
    }
    vec3 p0 = r.origin + r.tEnter * r.dir;
    float len = r.tExit - r.tEnter;
    vec3 entryN = rayEntryNormal(r);

    Dda v;
    ddaInit(v, p0, r.dir, len, 0.0);
    int mEntry = voxelMaterial(v.cell);
    TwoStep s;
    twoStepBegin(s, rayOutsideMaterial(r, mEntry));
    if (mEntry != s.cur) crossInto(s, mEntry, p0, entryN);

    Dda d;
    ddaInit(d, p0, r.dir, len, 0.5);
    float tLast = 0.0;
    int guard = ddaMaxCells();
    int cells = 0;
    bool done = twoStepDone(s);
    // As in material-mc: the inner loop crosses cubes without a vertex (one texel fetch each), the
    // outer loop intersects a surface cube's quads.
    for (int outer = 0; outer < guard && !done; ++outer) {
        bool surfaceCube = false;
        int pattern = 0;
        for (; cells < guard; ++cells) {
            pattern = snPattern(d.cell);
            if (pattern != 0) {
                surfaceCube = true;
                break;
            }
            float tEnd = ddaSegmentEnd(d);
            twoStepInterior(s, tEnd - tLast);
            tLast = tEnd;
            if (twoStepDone(s) || tEnd >= len) {
                done = true;
                break;
            }
            ddaAdvance(d);
        }
        if (!surfaceCube) break;
        ++cells;
        float tStart = d.t;
        float tEnd = ddaSegmentEnd(d);
        vec3 a = p0 + tStart * r.dir;
        float segLen = tEnd - tStart;
        float ht[kSnMaxHits];
        int hc[kSnMaxHits]; // (edge·2 + triangle)·2 + (far side is the high end)
        vec2 huv[kSnMaxHits];
        int hits = 0;
        // Only the set bits, lowest first (a SIMD rasteriser runs the loop as often as the lane with
        // the most crossed edges needs, not 12 times).
        for (int bitsLeft = pattern; bitsLeft != 0; bitsLeft &= bitsLeft - 1) {
            int k = findLSB(bitsLeft);
            int ax = k >> 2;
            ivec3 lowVoxel = snEdgeLowVoxel(d.cell, k);
            vec3 q[4];
            for (int j = 0; j < 4; ++j) q[j] = snVertex(snRingCube(lowVoxel, ax, j));
            for (int tri = 0; tri < 2; ++tri) {
                vec3 bary;
                float t = triangleHitBary(a, r.dir, q[0], q[1 + tri], q[2 + tri], kSnParallel, bary);
                if (!(t > kMtMinT && t <= segLen)) continue;
                bool dup = false;
                for (int h = 0; h < hits; ++h) dup = dup || abs(ht[h] - t) < kMtDuplicate;
                if (dup) continue;
                int code = (k * 2 + tri) * 2 + (bary.z < 0.0 ? 1 : 0);
                int pos = hits;
                while (pos > 0 && ht[pos - 1] > t) {
                    if (pos < kSnMaxHits) {
                        ht[pos] = ht[pos - 1];
                        hc[pos] = hc[pos - 1];
                        huv[pos] = huv[pos - 1];
                    }
                    --pos;
                }
                if (pos < kSnMaxHits) {
                    ht[pos] = t;
                    hc[pos] = code;
                    huv[pos] = bary.xy;
                    hits = min(hits + 1, kSnMaxHits);
                }
            }
        }
        for (int h = 0; h < hits; ++h) {
            int k = hc[h] >> 2;
            ivec3 lowVoxel = snEdgeLowVoxel(d.cell, k);
            int far = (hc[h] & 1) != 0 ? voxelMaterial(lowVoxel + snAxisUnit(k >> 2)) : voxelMaterial(lowVoxel);
            if (far == s.cur) continue;
            float th = tStart + ht[h];
            twoStepInterior(s, th - tLast);
            tLast = th;
            vec4 c = transitionColor(s.cur, far);
            if (twoStepWantsShading(c))
                c.rgb = phongHeadlight(c.rgb, p0 + th * r.dir,
                                       snShadingNormal(d.cell, k, (hc[h] >> 1) & 1, huv[h], r.dir), kPhongSmooth);
            twoStepCross(s, far, c);
            if (twoStepDone(s)) break;
        }
        if (twoStepDone(s)) break;
        twoStepInterior(s, tEnd - tLast);
        tLast = tEnd;
        if (twoStepDone(s) || tEnd >= len) break;
        ddaAdvance(d);
    }
    fragColor = finishPixel(s.acc);
}
