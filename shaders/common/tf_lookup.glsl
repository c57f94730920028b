// Colour TF lookup at a normalised embedding position (u, v) ∈ [0,1]², y up. The texture holds
// texel centres at ((x+½)/S, (r+½)/S), so (u, v) is used directly as the texture coordinate.
uniform sampler2D uColorTf;

vec4 lookupColorTf(vec2 uv) {
    return texture(uColorTf, uv);
}
