// Mode `preclass` (Fig. 5.6b): trilinear interpolation of pre-classified per-voxel colours.
// Colours are interpolated premultiplied (no dark fringes from transparent neighbours, §B.9.2).
#include "common/ray_setup.glsl"
uniform sampler3D uColorVolume;

vec4 sampleColor(vec3 p) {
    vec4 c = texture(uColorVolume, p / uVolumeSize);
    return c.a > 0.0 ? vec4(c.rgb / c.a, c.a) : vec4(0.0);
}

#include "common/raymarch.glsl"
