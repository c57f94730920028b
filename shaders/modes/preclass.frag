// Mode `preclass` (Fig. 5.6b): trilinear interpolation of pre-classified per-voxel colours.
// Colours are interpolated premultiplied (no dark fringes from transparent neighbours, docs/decisions.md D16).
#include "common/premultiplied.glsl"
#include "common/ray_setup.glsl"
uniform sampler3D uColorVolume;

vec4 sampleColor(vec3 p) {
    return unpremultiply(texture(uColorVolume, p / uVolumeSize));
}

#include "common/raymarch.glsl"
