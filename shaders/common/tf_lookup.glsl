// Colour TF lookup at a normalised embedding position (u, v) ∈ [0,1]², y up. The texture holds
// texel centres at ((x+½)/S, (r+½)/S), so (u, v) is used directly as the texture coordinate.
// It is premultiplied (render/VolumeTables.cpp): the filtered colour is divided by the filtered
// alpha, so a region's edge towards an empty texel keeps its colour and only fades (docs/decisions.md D16).
// Mirrored by core/TfTextures.cpp sampleColorTfBilinear.
#include "common/premultiplied.glsl"
uniform sampler2D uColorTf;

vec4 lookupColorTf(vec2 uv) {
    return unpremultiply(texture(uColorTf, uv));
}
