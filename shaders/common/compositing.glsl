// Front-to-back compositing with exact opacity correction (docs/decisions.md D1):
// a' = 1 − (1 − a)^(len / Δ0), Δ0 = 1 voxel; colours are straight (non-premultiplied).
uniform float uErtThreshold; // early ray termination at accumulated alpha ≥ this (docs/decisions.md D2)
uniform vec4 uBackground;

float correctOpacity(float a, float len) {
    return a >= 1.0 ? 1.0 : 1.0 - pow(1.0 - clamp(a, 0.0, 1.0), len);
}

void compositeSample(inout vec4 acc, vec3 rgb, float a) {
    float w = (1.0 - acc.a) * a;
    acc.rgb += w * rgb;
    acc.a += w;
}

// acc (premultiplied) over the straight background, returned straight: the colour is divided by
// the combined alpha (a no-op with an opaque background); no alpha at all gives the background's
// colour at alpha 0, as a cleared target. core/Color.h's overBackground is the same formula.
vec4 finishPixel(vec4 acc) {
    float t = 1.0 - acc.a;
    float a = acc.a + t * uBackground.a;
    if (!(a > 0.0)) return vec4(uBackground.rgb, 0.0);
    return vec4((acc.rgb + t * uBackground.a * uBackground.rgb) / a, a);
}
