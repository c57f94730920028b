// The fixed-step front-to-back ray march shared by the basic-TF modes. The including mode file
// defines `vec4 sampleColor(vec3 p)` (straight RGBA of the sample at voxel-space position p).
#include "common/ray_setup.glsl"
#include "common/compositing.glsl"
#include "common/empty_space.glsl"

out vec4 fragColor;

void main() {
    RayInfo r;
    vec4 acc = vec4(0.0);
    if (setupRay(gl_FragCoord.xy, r)) {
        int i = 0;
        while (i < r.samples) {
            float t = r.tEnter + float(i) * uStep;
            vec3 p = r.origin + t * r.dir;
            int next = skipEmpty(i, p, r);
            if (next != i) {
                i = next;
                continue;
            }
            vec4 c = sampleColor(p);
            if (c.a > 0.0) {
                float len = min(uStep, r.tExit - t);
                compositeSample(acc, c.rgb, correctOpacity(c.a, len));
                if (acc.a >= uErtThreshold) break;
            }
            ++i;
        }
    }
    fragColor = finishPixel(acc);
}
