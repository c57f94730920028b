// Mode `mip`: maximum of one chosen dimension along the ray (trilinear), shown as grey
// (max − min)/(max − min of the dimension over the unmasked voxels, Volume::unmaskedRange: the
// range of what shows; a masked outlier does not dim the image). Masked voxels hold that minimum.
// (The reference plugin showed max / the volume's maximum with 0 as the start, SPEC §B.2.4; mvr
// maps the visible range to black…white, so data with a positive minimum is not washed out.)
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
