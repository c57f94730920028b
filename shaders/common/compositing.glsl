// Front-to-back compositing with exact opacity correction (SPEC A.2.1):
// a' = 1 − (1 − a)^(len / Δ0), Δ0 = 1 voxel; colours are straight (non-premultiplied).
uniform float uErtThreshold; // early ray termination at accumulated alpha ≥ this (A.2.2)
uniform vec4 uBackground;

float correctOpacity(float a, float len) {
    return a >= 1.0 ? 1.0 : 1.0 - pow(1.0 - clamp(a, 0.0, 1.0), len);
}

void compositeSample(inout vec4 acc, vec3 rgb, float a) {
    float w = (1.0 - acc.a) * a;
    acc.rgb += w * rgb;
    acc.a += w;
}

vec4 finishPixel(vec4 acc) {
    return vec4(acc.rgb + (1.0 - acc.a) * uBackground.rgb, acc.a + (1.0 - acc.a) * uBackground.a);
}
