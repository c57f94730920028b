// Mode `nn` (thesis Fig. 5.6a): each sample takes the pre-classified colour of the voxel that
// contains it. The colour volume is premultiplied RGBA; masked voxels are transparent.
#include "common/premultiplied.glsl"
#include "common/ray_setup.glsl"
uniform sampler3D uColorVolume;

vec4 sampleColor(vec3 p) {
    return unpremultiply(texelFetch(uColorVolume, voxelInClip(p, textureSize(uColorVolume, 0)), 0));
}

#include "common/raymarch.glsl"
