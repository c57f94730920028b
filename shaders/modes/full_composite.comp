// Modes `full` and `material-full`: composite cached per-sample positions (or, with FIELD, the
// position field sampled along the ray) into the image — one invocation per planned ray, the
// same conventions as the basic modes (common/compositing.glsl) and the CPU compositors
// (pipeline/ColorRayCompositor, pipeline/MaterialRayCompositor), which are the oracle.
//   MATERIAL 0: colour = bilinear colour-TF lookup at the position.
//   MATERIAL 1: position → material id (nearest texel) → the two-step compositing shared by the
//               material modes (common/two_step.glsl), one piece per sample, 5-sample spike rule
//               with the NN fallback (pipeline/MaterialRayCompositor is the CPU mirror).
//   FIELD 1:    positions come from the field texture (u·o, v·o, o) at entry + i·Δ·dir.
#include "common/full_rays.glsl"
#include "common/ray_setup.glsl" // uniforms uStep, uVolumeSize (no per-pixel set-up is used here)
#include "common/compositing.glsl"

#ifndef MATERIAL
#define MATERIAL 0
#endif
#ifndef FIELD
#define FIELD 0
#endif

layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Rays { FullRay rays[]; };
#if !FIELD
layout(std430, binding = 1) readonly buffer Positions { vec2 positions[]; };
#endif
layout(std430, binding = 2) writeonly buffer Open { int stillOpen[]; }; // 1: resolved prefix not opaque

layout(rgba32f, binding = 0) uniform writeonly image2D uTarget;

uniform uint uRayCount;
uniform ivec2 uImageSize;

#if FIELD
uniform sampler3D uField;
#endif
#if MATERIAL
#include "common/two_step.glsl" // uTransitions, uMaterialVolume, uClutterRemoval, transitionColor, isSpike5
uniform usampler2D uMaterialIds;
uniform int uMaterialIdSize;
#else
#include "common/tf_lookup.glsl" // uColorTf, lookupColorTf (premultiplied texture)
#endif

vec2 positionOf(FullRay r, int i) {
#if FIELD
    vec3 p = r.entrySpan.xyz + (float(i) * uStep) * r.dir.xyz;
    vec3 e = texture(uField, p / uVolumeSize).xyz;
    if (e.z < 0.5) return vec2(-1.0);
    return e.xy / e.z;
#else
    return positions[r.info.w + i];
#endif
}

#if MATERIAL
int texelIndex(float u, int size) {
    if (!(u == u)) return 0;
    return clamp(int(floor(clamp(u, 0.0, 1.0) * float(size))), 0, size - 1);
}
int materialOf(vec2 p) {
    if (p.x < 0.0) return 0;
    return int(texelFetch(uMaterialIds, ivec2(texelIndex(p.x, uMaterialIdSize), texelIndex(p.y, uMaterialIdSize)), 0).r);
}
#endif

void main() {
    uint id = linearInvocation();
    if (id >= uRayCount) return;
    FullRay r = rays[id];
    int n = r.info.y;
#if FIELD
    int known = n;
#else
    int known = r.info.z;
#endif
    float span = r.entrySpan.w;
    vec4 acc = vec4(0.0);
    bool terminated = false;
#if MATERIAL
    if (known >= 1) {
        // The ray's material before sample 0: air through a face, its first material when it
        // starts inside the box (tEnter clamped to the near plane, stored in dir.w).
        int first = materialOf(positionOf(r, 0));
        int w0 = r.dir.w <= 0.0 ? first : 0;
        int w1 = w0;
        TwoStep s;
        twoStepBegin(s, w1);
        bool complete = known >= n;
        for (int c = 0; c < n; ++c) {
            if (!complete && c + 2 >= known) break;
            int w2 = materialOf(positionOf(r, c));
            int w3 = materialOf(positionOf(r, min(c + 1, n - 1)));
            int w4 = materialOf(positionOf(r, min(c + 2, n - 1)));
            if (uClutterRemoval && isSpike5(w0, w1, w2, w3, w4))
                w2 = voxelMaterial(ivec3(floor(r.entrySpan.xyz + (float(c) * uStep) * r.dir.xyz)));
            if (w2 != s.cur) twoStepCross(s, w2, transitionColor(s.cur, w2));
            twoStepInterior(s, min(uStep, span - float(c) * uStep));
            if (twoStepDone(s)) {
                terminated = true;
                break;
            }
            w0 = w1;
            w1 = w2;
        }
        acc = s.acc;
    }
#else
    for (int i = 0; i < known; ++i) {
        vec2 p = positionOf(r, i);
        if (p.x < 0.0) continue;
        vec4 c = lookupColorTf(p);
        if (c.a <= 0.0) continue;
        compositeSample(acc, c.rgb, correctOpacity(c.a, min(uStep, span - float(i) * uStep)));
        if (acc.a >= uErtThreshold) {
            terminated = true;
            break;
        }
    }
#endif
    stillOpen[id] = (!terminated && known < n) ? 1 : 0;
    imageStore(uTarget, pixelTexel(r.info.x, uImageSize), finishPixel(acc));
}
