// Baseline for the benchmark: a plain 1-D TF composite of one channel (what a scalar volume
// renderer does), measured in the same run as the modes it is compared with.
#include "common/ray_setup.glsl"
uniform sampler3D uChannelVolume;
uniform sampler2D uRamp;     // 256×1 RGBA
uniform vec2 uChannelRange;  // min, max

vec4 sampleColor(vec3 p) {
    vec2 s = texture(uChannelVolume, p / uVolumeSize).rg; // (x·o, o)
    float v = s.y > 0.0 ? s.x / s.y : uChannelRange.x;
    float x = (v - uChannelRange.x) / max(uChannelRange.y - uChannelRange.x, 1e-30);
    return texture(uRamp, vec2(clamp(x, 0.0, 1.0), 0.5));
}

#include "common/raymarch.glsl"
