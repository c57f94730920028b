// Empty-space skipping: an occupancy grid of bricks (1 = something in or within one voxel of the
// brick can be visible under the current TF). A ray in an empty brick leaps to the last sample
// index before the brick's exit, so the sample lattice — and therefore the image — is unchanged.
uniform bool uSkipEmpty;
uniform usampler3D uOccupancy;
uniform float uBrickSize;

// Returns the index of the next sample to process (> i) if sample i lies in an empty brick,
// or i itself when the brick is occupied.
int skipEmpty(int i, vec3 p, in RayInfo r) {
    if (!uSkipEmpty) return i;
    ivec3 grid = textureSize(uOccupancy, 0);
    ivec3 b = clamp(ivec3(floor(p / uBrickSize)), ivec3(0), grid - 1);
    if (texelFetch(uOccupancy, b, 0).r != 0u) return i;
    vec3 lo = vec3(b) * uBrickSize;
    float tb = boxExit(r.origin, r.dir, lo, lo + vec3(uBrickSize));
    int next = int(floor((tb - r.tEnter) / uStep));
    return max(i + 1, next);
}
