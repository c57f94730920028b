// Mode `nn` (thesis Fig. 5.6a): each sample takes the pre-classified colour of the voxel that
// contains it. The colour volume is premultiplied RGBA; masked voxels are transparent.
#include "common/premultiplied.glsl"
#include "common/ray_setup.glsl"
uniform sampler3D uColorVolume;

vec4 sampleColor(vec3 p) {
    ivec3 size = textureSize(uColorVolume, 0);
    ivec3 v = clamp(ivec3(floor(p)), ivec3(0), size - 1);
    return unpremultiply(texelFetch(uColorVolume, v, 0));
}

#include "common/raymarch.glsl"
