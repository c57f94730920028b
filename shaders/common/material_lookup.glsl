// Tables of the two-step (material) TF (docs/decisions.md K4, D5): integer material IDs (0 = air, up to
// 255 materials) read with texelFetch, and the 256² transition image whose texel
// (x = to/current, y = from/previous) holds T[from][to]. Needs common/ray_setup.glsl (uVolumeSize).
uniform usampler3D uMaterialVolume; // per-voxel material ID (R8UI, NEAREST); masked voxels are 0
uniform sampler2D uTransitions;     // RGBA32F 256×256, straight colours

// Material of voxel v; indices outside the volume are clamped to its border, as in the reference plugin.
int voxelMaterial(ivec3 v) {
    ivec3 hi = ivec3(uVolumeSize) - 1;
    return int(texelFetch(uMaterialVolume, clamp(v, ivec3(0), hi), 0).r);
}

// T[from][to]: interior colour of `to` when from == to, else the interface colour of the crossing.
vec4 transitionColor(int from, int to) {
    return texelFetch(uTransitions, ivec2(to, from), 0);
}
