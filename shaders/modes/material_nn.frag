// Mode `material-nn` (thesis Fig. 5.6e, with the fixes of docs/decisions.md D11): an exact voxel
// DDA over the per-voxel material IDs from the ray's entry to its exit. Each voxel is one piece of
// the two-step sequence: its material over its own segment length. Clutter removal (3-sample
// rule) looks one voxel ahead; past the last voxel the look-ahead repeats its material, so the
// last voxel is composited like every other. A material change composites the interface at the
// crossing, shaded (0.1 / 0.9 / 128) with the normal of the entered voxel face — the clip-box face
// normal where the ray enters the box.
#include "common/ray_setup.glsl"
#include "common/two_step.glsl"
#include "common/dda.glsl"

out vec4 fragColor;

void main() {
    RayInfo r;
    if (!setupRay(gl_FragCoord.xy, r)) {
        fragColor = finishPixel(vec4(0.0));
        return;
    }
    vec3 p0 = r.origin + r.tEnter * r.dir;
    float len = r.tExit - r.tEnter;
    vec3 entryN = rayEntryNormal(r);
    Dda d;
    ddaInit(d, p0, r.dir, len, 0.0);

    // The current piece (voxel d.cell over [t0, t1]) and its look-ahead.
    int m = voxelMaterial(d.cell);
    float t0 = 0.0;
    float t1 = ddaSegmentEnd(d);
    vec3 n = entryN;
    bool last = t1 >= len;

    TwoStep s;
    twoStepBegin(s, rayOutsideMaterial(r, m));
    int guard = ddaMaxCells();
    for (int it = 0; it < guard; ++it) {
        int mNext = m;
        float nt1 = t1;
        vec3 nn = n;
        if (!last) {
            ddaAdvance(d);
            mNext = voxelMaterial(d.cell);
            nt1 = ddaSegmentEnd(d);
            nn = ddaFaceNormal(d, entryN);
        }
        int mc = uClutterRemoval ? clutter3(s.cur, m, mNext) : m;
        if (mc != s.cur) {
            vec4 c = transitionColor(s.cur, mc);
            if (twoStepWantsShading(c)) c.rgb = phongHeadlight(c.rgb, p0 + t0 * r.dir, n, kPhongNN);
            twoStepCross(s, mc, c);
        }
        twoStepInterior(s, t1 - t0);
        if (last || twoStepDone(s)) break;
        last = nt1 >= len;
        m = mNext;
        t0 = t1;
        t1 = nt1;
        n = nn;
    }
    fragColor = finishPixel(s.acc);
}
