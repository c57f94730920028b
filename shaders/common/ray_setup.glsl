// Analytic ray set-up (docs/decisions.md D3), mirrored on the CPU by core/RayGeometry and the oracle.
// The pixel's ray starts on the near plane; it is clipped against the clip box by a slab test
// that never divides by (nearly) zero, so axis-parallel rays and origins on a face are safe.
uniform vec3 uEye;        // camera position
uniform vec3 uForward;    // unit view direction
uniform vec3 uRight;      // right · tan(fov/2) · aspect
uniform vec3 uUpScaled;   // up · tan(fov/2)
uniform float uNear;      // near-plane distance
uniform vec2 uViewport;   // width, height in pixels
uniform vec3 uBoxLo;      // clip box in voxel units
uniform vec3 uBoxHi;
uniform vec3 uVolumeSize; // W, H, Z
uniform float uStep;      // sample distance in voxels

const float kParallelEps = 1e-7;
const float kMinSpan = 1e-6;

struct RayInfo {
    vec3 origin;
    vec3 dir;
    float tEnter;
    float tExit;
    int samples;
};

// The voxel that holds p, never one that the clip box removes entirely: the first sample sits
// exactly on a clip face, and on a face at a voxel boundary floor(p) would take the clipped-away
// voxel beyond it (by rounding either way). core/RayGeometry's voxelInClip mirrors this.
ivec3 voxelInClip(vec3 p, ivec3 size) {
    ivec3 lo = max(ivec3(floor(uBoxLo)), ivec3(0));
    ivec3 hi = min(ivec3(ceil(uBoxHi)) - 1, size - 1);
    return clamp(ivec3(floor(p)), lo, max(lo, hi));
}

// Slab test against [lo, hi]; returns false for a miss. t is clamped to ≥ 0 (the near plane).
bool intersectBox(vec3 o, vec3 d, vec3 lo, vec3 hi, out float t0, out float t1) {
    t0 = 0.0;
    t1 = 3.0e38;
    for (int i = 0; i < 3; ++i) {
        if (abs(d[i]) < kParallelEps) {
            if (o[i] < lo[i] || o[i] > hi[i]) return false;
            continue;
        }
        float inv = 1.0 / d[i];
        float a = (lo[i] - o[i]) * inv;
        float b = (hi[i] - o[i]) * inv;
        t0 = max(t0, min(a, b));
        t1 = min(t1, max(a, b));
    }
    return t1 - t0 > kMinSpan;
}

// Exit distance of a ray from a box it is inside of (used to leap over empty bricks).
float boxExit(vec3 o, vec3 d, vec3 lo, vec3 hi) {
    float t1 = 3.0e38;
    for (int i = 0; i < 3; ++i) {
        if (abs(d[i]) < kParallelEps) continue;
        float inv = 1.0 / d[i];
        t1 = min(t1, max((lo[i] - o[i]) * inv, (hi[i] - o[i]) * inv));
    }
    return t1;
}

// Pixel (x, y) with y counted from the top row of the image.
bool setupRay(vec2 fragCoord, out RayInfo r) {
    // gl_FragCoord has y up; the image's row 0 is the top.
    vec2 ndc = vec2(2.0 * fragCoord.x / uViewport.x - 1.0, 2.0 * fragCoord.y / uViewport.y - 1.0);
    vec3 dirCam = uForward + uRight * ndc.x + uUpScaled * ndc.y;
    r.origin = uEye + dirCam * uNear;
    r.dir = normalize(dirCam);
    r.samples = 0;
    if (!intersectBox(r.origin, r.dir, uBoxLo, uBoxHi, r.tEnter, r.tExit)) return false;
    r.samples = max(1, int(ceil((r.tExit - r.tEnter) / uStep)));
    return true;
}
