// Modes `full` and `material-full`: composite cached per-sample positions (or, with FIELD, the
// position field sampled along the ray) into the image — one invocation per planned ray, the
// same conventions as the basic modes (common/compositing.glsl) and the CPU compositors
// (pipeline/ColorRayCompositor, pipeline/MaterialRayCompositor), which are the oracle.
//   MATERIAL 0: colour = bilinear colour-TF lookup at the position.
//   MATERIAL 1: position → material id (nearest texel) → two-step material compositing on a
//               5-sample window with optional clutter removal (pipeline/MaterialRayCompositor).
//   FIELD 1:    positions come from the field texture (u·o, v·o, o) at entry + i·Δ·dir.
#include "common/full_rays.glsl"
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
uniform float uStep;

#if FIELD
uniform sampler3D uField;
uniform vec3 uVolumeSize;
#endif
#if MATERIAL
uniform usampler2D uMaterialIds;
uniform sampler2D uTransitions; // texel (x = to/current, y = from/previous)
uniform usampler3D uVoxelMaterials;
uniform int uMaterialIdSize;
uniform bool uClutterRemoval;
#else
uniform sampler2D uColorTf;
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
int voxelMaterialAt(vec3 p) {
    ivec3 size = textureSize(uVoxelMaterials, 0);
    ivec3 v = clamp(ivec3(floor(p)), ivec3(0), size - 1);
    return int(texelFetch(uVoxelMaterials, v, 0).r);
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
        int prev2 = -1;
        int prev1 = materialOf(positionOf(r, 0));
        bool complete = known >= n;
        for (int i = 1; i < n && !terminated; ++i) {
            if (!complete && i + 2 >= known) break;
            int cur = materialOf(positionOf(r, i));
            int next1 = materialOf(positionOf(r, min(i + 1, n - 1)));
            int next2 = materialOf(positionOf(r, min(i + 2, n - 1)));
            if (uClutterRemoval && prev2 == prev1 && next1 == next2 && cur != prev1 && cur != next1)
                cur = voxelMaterialAt(r.entrySpan.xyz + (float(i) * uStep) * r.dir.xyz);
            vec4 c = texelFetch(uTransitions, ivec2(cur, prev1), 0);
            if (c.a > 0.0) {
                float a = cur == prev1 ? correctOpacity(c.a, min(uStep, span - float(i) * uStep)) : clamp(c.a, 0.0, 1.0);
                compositeSample(acc, c.rgb, a);
                if (acc.a >= uErtThreshold) terminated = true;
            }
            prev2 = prev1;
            prev1 = cur;
        }
    }
#else
    for (int i = 0; i < known; ++i) {
        vec2 p = positionOf(r, i);
        if (p.x < 0.0) continue;
        vec4 c = texture(uColorTf, p);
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
