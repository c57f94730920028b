// Mode `embedded` (Fig. 5.6c): trilinear interpolation of the voxels' normalised embedding
// positions, then a bilinear colour-TF lookup. The volume stores (u·o, v·o, o) with o = 0 for
// masked voxels, so masked neighbours do not drag the position; o < ½ is air.
#include "common/ray_setup.glsl"
#include "common/tf_lookup.glsl"
uniform sampler3D uEmbeddingVolume;

vec4 sampleColor(vec3 p) {
    vec3 e = texture(uEmbeddingVolume, p / uVolumeSize).xyz;
    if (e.z < 0.5) return vec4(0.0);
    return lookupColorTf(e.xy / e.z);
}

#include "common/raymarch.glsl"
