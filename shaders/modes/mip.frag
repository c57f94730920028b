// Mode `mip`: maximum of one chosen dimension along the ray (trilinear), shown as grey
// (max − min)/(max − min of the dimension over the unmasked voxels, Volume::unmaskedRange: the
// range of what shows; a masked outlier does not dim the image). Masked voxels are air (o < ½,
// o-weighted values as in `embedded`); a ray through air only shows the background.
// (The reference plugin showed max / the volume's maximum with 0 as the start, docs/decisions.md D18; mvr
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
    bool hit = false;
    for (int i = 0; i < r.samples; ++i) {
        vec3 p = r.origin + (r.tEnter + float(i) * uStep) * r.dir;
        vec2 s = texture(uChannelVolume, p / uVolumeSize).rg; // (x·o, o)
        if (s.y < 0.5) continue; // air: masked voxels around it
        hit = true;
        m = max(m, s.x / s.y);
    }
    if (!hit) { // only air on this ray: the background shows, as in the other modes
        fragColor = finishPixel(vec4(0.0));
        return;
    }
    float g = (m - uChannelRange.x) / max(uChannelRange.y - uChannelRange.x, 1e-30);
    fragColor = finishPixel(vec4(vec3(clamp(g, 0.0, 1.0)), 1.0));
}
