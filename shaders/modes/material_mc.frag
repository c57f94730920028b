// Mode `material-mc` (thesis Fig. 5.6f, docs/decisions.md K5 with the D12 fixes): a DDA over the dual
// grid (marching-cubes cells whose corners are voxel centres, boundaries at integer + ½). Each cell
// is classified from the ray's perspective (corner bit set iff its material differs from the
// ray's current material); its classic MC triangles (edge-midpoint vertices, IDs are categorical)
// are intersected with the cell's segment (Möller–Trumbore, at most the 3 nearest hits, sorted),
// and the hits alternate between the "other" material and the current one. Between events the
// current material's interior is composited, at each hit the interface once (shaded 0.1 / 1.0 / 64
// with the triangle normal facing the viewer) — interiors regardless of the interface alpha. The
// last, partial cell is processed like the others.
//  * "Other" material of a cell with three or more materials: the most frequent material among
//    the differing corners, ties to the lowest ID.
//  * A cell with no corner of the current material (possible only after a multi-material cell)
//    switches the ray to that majority material at the cell's entry, shaded with the entered face's
//    normal.
//  * Clutter removal: the material volume bound here is the one with isolated voxels replaced
//    (render/MaterialTables: removeIsolatedVoxels), a per-voxel form of the spike rule.
#include "common/ray_setup.glsl"
#include "common/two_step.glsl"
#include "common/dda.glsl"
#include "common/triangle_hit.glsl"

uniform isampler2D uMcTriTable; // 16 × 256 (R8I): the classic triangle table, −1 terminated

out vec4 fragColor;

const ivec3 kCorner[8] = ivec3[8](ivec3(0, 0, 0), ivec3(1, 0, 0), ivec3(1, 1, 0), ivec3(0, 1, 0), ivec3(0, 0, 1),
                                  ivec3(1, 0, 1), ivec3(1, 1, 1), ivec3(0, 1, 1));
const ivec2 kEdge[12] = ivec2[12](ivec2(0, 1), ivec2(1, 2), ivec2(2, 3), ivec2(3, 0), ivec2(4, 5), ivec2(5, 6),
                                  ivec2(6, 7), ivec2(7, 4), ivec2(0, 4), ivec2(1, 5), ivec2(2, 6), ivec2(3, 7));
const float kMtMinT = 1e-5;      // hits within this of the cell entry belong to the previous cell
const float kMtDuplicate = 1e-5; // hits closer than this are one crossing (a shared edge)

vec3 edgeMidpoint(vec3 origin, int e) {
    return origin + 0.5 * vec3(kCorner[kEdge[e].x] + kCorner[kEdge[e].y]);
}

// Interface into material `to` at position pos with unit normal n (facing the viewer).
void crossInto(inout TwoStep s, int to, vec3 pos, vec3 n) {
    vec4 c = transitionColor(s.cur, to);
    if (twoStepWantsShading(c)) c.rgb = phongHeadlight(c.rgb, pos, n, kPhongSmooth);
    twoStepCross(s, to, c);
}

void main() {
    RayInfo r;
    if (!setupRay(gl_FragCoord.xy, r)) {
        fragColor = finishPixel(vec4(0.0));
        return;
    }
    vec3 p0 = r.origin + r.tEnter * r.dir;
    float len = r.tExit - r.tEnter;
    vec3 lastNormal = rayEntryNormal(r);

    // The material at the entry: the voxel the ray enters first.
    Dda v;
    ddaInit(v, p0, r.dir, len, 0.0);
    int mEntry = voxelMaterial(v.cell);
    TwoStep s;
    twoStepBegin(s, rayOutsideMaterial(r, mEntry));
    if (mEntry != s.cur) crossInto(s, mEntry, p0, lastNormal);

    Dda d;
    ddaInit(d, p0, r.dir, len, 0.5);
    float tLast = 0.0; // distance of the last event (interiors are composited up to each event)
    int guard = ddaMaxCells();
    int cells = 0;
    bool done = twoStepDone(s);
    // SIMD software rasterisers (llvmpipe) execute both sides of every `if` under a lane mask, so
    // the triangle work must not sit in the per-cell loop: the inner loop crosses cells whose
    // corners all hold the current material and leaves at a cell that may hold a surface; the
    // outer loop intersects that cell's triangles (as often as the busiest lane needs it).
    for (int outer = 0; outer < guard && !done; ++outer) {
        bool surfaceCell = false;
        int mats[8];
        int index = 0;
        for (; cells < guard; ++cells) {
            index = 0;
            for (int k = 0; k < 8; ++k) {
                mats[k] = voxelMaterial(d.cell + kCorner[k]);
                if (mats[k] != s.cur) index |= 1 << k;
            }
            if (index != 0) {
                surfaceCell = true;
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
        if (!surfaceCell) break;
        ++cells;
        float tStart = d.t;
        float tEnd = ddaSegmentEnd(d);
        // The majority of the differing corners, ties to the lowest ID.
        int other = -1, best = 0;
        for (int k = 0; k < 8; ++k) {
            if (mats[k] == s.cur) continue;
            int count = 0;
            for (int j = 0; j < 8; ++j) count += mats[j] == mats[k] ? 1 : 0;
            if (count > best || (count == best && mats[k] < other)) {
                best = count;
                other = mats[k];
            }
        }
        if (index == 255) {
            // No corner holds the current material: switch at the cell's entry.
            twoStepInterior(s, tStart - tLast);
            tLast = tStart;
            vec3 fn = ddaFaceNormal(d, lastNormal);
            crossInto(s, other, p0 + tStart * r.dir, fn);
            lastNormal = fn;
        } else {
            vec3 a = p0 + tStart * r.dir;
            float segLen = tEnd - tStart;
            vec3 origin = vec3(d.cell) + 0.5;
            float ht[3];
            vec3 hn[3];
            int hits = 0;
            for (int k = 0; k < 15; k += 3) {
                int e0 = texelFetch(uMcTriTable, ivec2(k, index), 0).r;
                if (e0 < 0) break;
                int e1 = texelFetch(uMcTriTable, ivec2(k + 1, index), 0).r;
                int e2 = texelFetch(uMcTriTable, ivec2(k + 2, index), 0).r;
                vec3 q0 = edgeMidpoint(origin, e0);
                vec3 q1 = edgeMidpoint(origin, e1);
                vec3 q2 = edgeMidpoint(origin, e2);
                float t = triangleHit(a, r.dir, q0, q1, q2);
                if (!(t > kMtMinT && t <= segLen)) continue;
                bool dup = false;
                for (int h = 0; h < hits; ++h) dup = dup || abs(ht[h] - t) < kMtDuplicate;
                if (dup) continue;
                vec3 nrm = cross(q1 - q0, q2 - q0);
                float nl = length(nrm);
                nrm = nl > 1e-12 ? nrm / nl : lastNormal;
                if (dot(nrm, r.dir) > 0.0) nrm = -nrm;
                // Insert sorted, keeping the 3 nearest.
                int pos = hits;
                while (pos > 0 && ht[pos - 1] > t) {
                    if (pos < 3) {
                        ht[pos] = ht[pos - 1];
                        hn[pos] = hn[pos - 1];
                    }
                    --pos;
                }
                if (pos < 3) {
                    ht[pos] = t;
                    hn[pos] = nrm;
                    hits = min(hits + 1, 3);
                }
            }
            int here = s.cur;
            for (int h = 0; h < hits; ++h) {
                float th = tStart + ht[h];
                twoStepInterior(s, th - tLast);
                tLast = th;
                crossInto(s, (h % 2 == 0) ? other : here, p0 + th * r.dir, hn[h]);
                lastNormal = hn[h];
                if (twoStepDone(s)) break;
            }
        }
        if (twoStepDone(s)) break;
        twoStepInterior(s, tEnd - tLast);
        tLast = tEnd;
        if (twoStepDone(s) || tEnd >= len) break;
        ddaAdvance(d);
    }
    fragColor = finishPixel(s.acc);
}
