// Two-step (material) TF semantics shared by every material mode (docs/decisions.md K4 with D1, D11–D13):
// a ray is a sequence of (material, position, segment length) pieces. The compositor keeps the
// ray's current material; a piece of another material first composites the interface colour
// T[current][new] once, at full (uncorrected) alpha, optionally Phong shaded, and then its
// interior T[m][m] over the piece's length with the exact opacity correction
// α' = 1 − (1 − α)^len (len in voxels). Interiors are composited whatever the interface alpha.
// The ray starts in air (0) when it enters the clip box through a face (the clipped-away part is
// air, so a cut shows its surface) and in its first material when it starts inside the box at the
// near plane. Clutter rules (D14) operate on the material sequence.
// Needs common/ray_setup.glsl first. Mirrored by render/MaterialReference.cpp.
#include "common/compositing.glsl"
#include "common/material_lookup.glsl"
#include "common/shading.glsl"

uniform bool uShading;
uniform bool uClutterRemoval;

const float kShadeMinAlpha = 0.01; // interfaces at or below this alpha are not shaded

struct TwoStep {
    vec4 acc;      // premultiplied accumulated colour
    int cur;       // the ray's current material
    vec4 interior; // T[cur][cur]
};

void twoStepBegin(out TwoStep s, int m) {
    s.acc = vec4(0.0);
    s.cur = m;
    s.interior = transitionColor(m, m);
}

bool twoStepDone(TwoStep s) {
    return s.acc.a >= uErtThreshold;
}

// Whether an interface colour gets shaded (the caller then computes a normal).
bool twoStepWantsShading(vec4 c) {
    return uShading && c.a > kShadeMinAlpha;
}

// The crossing into material `to` with its (possibly shaded) interface colour c.
void twoStepCross(inout TwoStep s, int to, vec4 c) {
    if (c.a > 0.0) compositeSample(s.acc, c.rgb, min(c.a, 1.0));
    s.cur = to;
    s.interior = transitionColor(to, to);
}

// The interior of the current material over len voxels.
void twoStepInterior(inout TwoStep s, float len) {
    if (len > 0.0 && s.interior.a > 0.0) compositeSample(s.acc, s.interior.rgb, correctOpacity(s.interior.a, len));
}

// The 3-sample clutter rule of material-nn (docs/decisions.md K4): a material that differs from both neighbours
// takes the previous one.
int clutter3(int prev, int cur, int next) {
    return (cur != prev && cur != next) ? prev : cur;
}

// The 5-sample spike test (docs/decisions.md K4): m2 is an isolated one-sample spike between two runs.
bool isSpike5(int m0, int m1, int m2, int m3, int m4) {
    return m0 == m1 && m3 == m4 && m2 != m1 && m2 != m3;
}

// Whether the ray starts inside the clip box (camera inside: the ray begins at the near plane).
bool rayStartsInside(RayInfo r) {
    return r.tEnter <= 0.0;
}

// Normal of the clip-box face through which the ray entered, facing the viewer (the "clip-plane
// normal" of the reference's surface shading, docs/decisions.md K4); −dir when the ray starts
// inside. Never NaN.
vec3 rayEntryNormal(RayInfo r) {
    if (rayStartsInside(r)) return -r.dir;
    int axis = -1;
    float best = -3.0e38;
    for (int i = 0; i < 3; ++i) {
        if (abs(r.dir[i]) < kParallelEps) continue;
        float inv = 1.0 / r.dir[i];
        float t = min((uBoxLo[i] - r.origin[i]) * inv, (uBoxHi[i] - r.origin[i]) * inv);
        if (t > best) {
            best = t;
            axis = i;
        }
    }
    if (axis < 0) return -r.dir;
    vec3 n = vec3(0.0);
    n[axis] = r.dir[axis] > 0.0 ? -1.0 : 1.0;
    return n;
}

// The ray's material before its first sample: air, or the first material when it starts inside.
int rayOutsideMaterial(RayInfo r, int first) {
    return rayStartsInside(r) ? first : 0;
}
