// Mode `mip`: maximum of one chosen dimension along the ray (trilinear), shown as grey
// (max − min)/(max − min of the dimension). Masked voxels hold the dimension's minimum.
#include "common/ray_setup.glsl"
#include "common/compositing.glsl"
uniform sampler3D uChannelVolume;
uniform vec2 uChannelRange; // min, max

out vec4 fragColor;

void main() {
    RayInfo r;
    if (!setupRay(gl_FragCoord.xy, r)) {
        fragColor = finishPixel(vec4(0.0));
        return;
    }
    float m = uChannelRange.x;
    for (int i = 0; i < r.samples; ++i) {
        vec3 p = r.origin + (r.tEnter + float(i) * uStep) * r.dir;
        m = max(m, texture(uChannelVolume, p / uVolumeSize).r);
    }
    float g = (m - uChannelRange.x) / max(uChannelRange.y - uChannelRange.x, 1e-30);
    fragColor = finishPixel(vec4(vec3(clamp(g, 0.0, 1.0)), 1.0));
}
