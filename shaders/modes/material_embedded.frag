// Mode `material-embedded` (thesis Fig. 5.6g, docs/decisions.md K4 with the D13
// fixes): fixed steps Δ on the basic modes' sample lattice; a sample's material is the material-ID
// texel at the trilinearly interpolated normalised embedding position (o < ½ → air). A 5-sample
// window with two samples of look-ahead (the position freezes at the last sample, so the last
// samples reach the window centre) feeds the spike rule with the NN fallback (the material of the
// voxel containing the sample). Each sample is one two-step piece over its segment
// min(Δ, tExit − t). Shading (0.1 / 1.0 / 64, headlight) evaluates Phong at the bisection-refined
// surface position with the three-probe normal; the entry into the clip box uses its face normal.
#include "common/ray_setup.glsl"
#include "common/two_step.glsl"

uniform sampler3D uEmbeddingVolume; // (u·o, v·o, o) per voxel, LINEAR
uniform usampler2D uMaterialIds;    // 1024² material-ID image (R8UI), texel (x, row), row 0 = v 0

int idTexel(float u, int size) {
    return u > 0.0 ? min(int(floor(u * float(size))), size - 1) : 0;
}

int materialAt(vec3 p) {
    vec3 e = texture(uEmbeddingVolume, p / uVolumeSize).xyz;
    if (e.z < 0.5) return 0;
    int size = textureSize(uMaterialIds, 0).x;
    vec2 uv = e.xy / e.z;
    return int(texelFetch(uMaterialIds, ivec2(idTexel(uv.x, size), idTexel(uv.y, size)), 0).r);
}

int nnMaterial(vec3 p) {
    return voxelMaterial(ivec3(floor(p)));
}

#include "common/material_surface.glsl"

// Shading needs the surface refinement; its code is compiled only into the shaded variant
// (modes/material_embedded_shaded.frag defines MVR_MATERIAL_SHADING), because a SIMD software
// rasteriser pays for code it skips. The renderer picks the variant from settings.shading.
#ifdef MVR_MATERIAL_SHADING
const bool kShadingVariant = true;
#else
const bool kShadingVariant = false;
#endif

out vec4 fragColor;

vec3 samplePos(RayInfo r, int i) {
    return r.origin + (r.tEnter + float(i) * uStep) * r.dir;
}

void main() {
    RayInfo r;
    if (!setupRay(gl_FragCoord.xy, r)) {
        fragColor = finishPixel(vec4(0.0));
        return;
    }
    int n = r.samples;
    // Window: w0 = m[c−2], w1 = m[c−1] (both after clutter correction), w2 = m[c], w3 = m[c+1],
    // w4 = m[c+2]; indices past the end repeat the last sample.
    int w2 = materialAt(samplePos(r, 0));
    int w3 = materialAt(samplePos(r, min(1, n - 1)));
    int w4 = materialAt(samplePos(r, min(2, n - 1)));
    int w0 = rayOutsideMaterial(r, w2);
    int w1 = w0;
    TwoStep s;
    twoStepBegin(s, w1);
    vec3 entryN = rayEntryNormal(r);
    // SIMD software rasterisers (llvmpipe) execute both sides of every `if` under a lane mask, so
    // the expensive surface refinement must not sit inside the per-sample loop: the inner loop
    // marches until a sample needs it and leaves; the refinement runs once per outer iteration (as
    // often as the busiest lane needs it, not once per sample), then the march resumes at the same
    // sample. Re-entering repeats the sample's clutter rule, which is idempotent.
    bool haveShaded = false;
    vec3 shadedRgb = vec3(0.0);
    bool done = false;
    int c = 0;
    for (int outer = 0; outer < 2 * n + 2 && c < n && !done; ++outer) {
        bool refine = false;
        for (; c < n; ++c) {
            float t = r.tEnter + float(c) * uStep;
            vec3 p = r.origin + t * r.dir;
            if (uClutterRemoval && isSpike5(w0, w1, w2, w3, w4)) w2 = nnMaterial(p);
            if (w2 != s.cur) {
                vec4 col = transitionColor(s.cur, w2);
                if (kShadingVariant && twoStepWantsShading(col)) {
                    if (c == 0) {
                        col.rgb = phongHeadlight(col.rgb, p, entryN, kPhongSmooth);
                    } else if (!haveShaded) {
                        refine = true;
                        break;
                    } else {
                        col.rgb = shadedRgb;
                    }
                }
                haveShaded = false;
                twoStepCross(s, w2, col);
            }
            twoStepInterior(s, min(uStep, r.tExit - t));
            if (twoStepDone(s)) {
                done = true;
                break;
            }
            w0 = w1;
            w1 = w2;
            w2 = w3;
            w3 = w4;
            if (c + 3 < n) w4 = materialAt(samplePos(r, c + 3));
        }
#ifdef MVR_MATERIAL_SHADING
        if (refine) {
            // Bisection-refined surface position (used for lighting only) and three-probe normal;
            // either failing leaves the interface unshaded.
            shadedRgb = transitionColor(s.cur, w2).rgb;
            vec3 surf, nrm;
            if (findSurface(samplePos(r, c - 1), uStep * r.dir, 10, 0.5, surf) &&
                estimateNormal(surf, r.dir, uStep, w2, w0, w1, w3, w4, nrm))
                shadedRgb = phongHeadlight(shadedRgb, surf, nrm, kPhongSmooth);
            haveShaded = true;
        }
#endif
    }
    fragColor = finishPixel(s.acc);
}
