// Surface refinement and normal estimate of the interpolating material modes (docs/decisions.md
// K4, with the fixes of D13). The including mode defines, before this file:
//   int materialAt(vec3 p);   // material of the interpolated sample at voxel-space position p
//   int nnMaterial(vec3 p);   // the clutter fallback: material of the voxel containing p
// Needs common/two_step.glsl (uClutterRemoval, isSpike5). Mirrored by render/MaterialReference.cpp.

// Bisection for the first material change along low → low + k·stepVec (k ≤ 6, the bracket is
// extended at most five times). `bias` places the split (0.5 unbiased, 0.2 towards low). Always
// `iterations` splits: the reference's early stop at |high − low| < 0.01 is a tie for the probes'
// bracket Δ/2 · 0.2² = 0.01 at Δ = 1/2 that float rounding decides differently on each device.
// Returns false when no change is found; `pos` is then meaningless and must not be used.
bool findSurface(vec3 low, vec3 stepVec, int iterations, float bias, out vec3 pos) {
    pos = low;
    int mLow = materialAt(low);
    vec3 high = low + stepVec;
    int mHigh = materialAt(high);
    for (int k = 0; k < 5 && mHigh == mLow; ++k) {
        high += stepVec;
        mHigh = materialAt(high);
    }
    if (mHigh == mLow) return false;
    for (int i = 0; i < iterations; ++i) {
        vec3 mid = low + bias * (high - low);
        if (materialAt(mid) != mLow) high = mid;
        else low = mid;
    }
    pos = 0.5 * (low + high);
    return true;
}

// An orthonormal pair (e1, e2) perpendicular to the unit vector d, continuous and defined for
// every d (Duff et al., "Building an orthonormal basis, revisited", 2017): s + d.z is never 0.
void orthonormalBasis(vec3 d, out vec3 e1, out vec3 e2) {
    float s = d.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + d.z);
    float b = d.x * d.y * a;
    e1 = vec3(1.0 + s * d.x * d.x * a, s * b, -s * d.x);
    e2 = vec3(b, s + d.y * d.y * a, -d.y);
}

// Probe direction k (0, 1, 2): e1 rotated by k·120° about the ray — always perpendicular to the
// ray and pairwise independent (the reference's were parallel or NaN for some rays).
vec3 probeDirection(vec3 e1, vec3 e2, int k) {
    if (k == 0) return e1;
    return -0.5 * e1 + (k == 1 ? 0.8660254037844386 : -0.8660254037844386) * e2;
}

// Three-probe normal at surfacePos for a crossing into material `cur` along the unit ray `dir`
// with step `stepLen`; w0, w1, w3, w4 are the sample window's neighbours of the crossing (for the
// clutter rule at the probe points). Returns false (no shading) when two or more probes find no
// surface or the probe triangle is degenerate; n then is meaningless. n faces the viewer.
bool estimateNormal(vec3 surfacePos, vec3 dir, float stepLen, int cur, int w0, int w1, int w3, int w4,
                    out vec3 n) {
    n = -dir;
    vec3 e1, e2;
    orthonormalBasis(dir, e1, e2);
    float offset = clamp(0.2 * stepLen, 0.1, 0.5);
    vec3 halfStep = 0.5 * stepLen * dir;
    vec3 found[3];
    int failed = 0;
    for (int k = 0; k < 3; ++k) {
        vec3 start = surfacePos + offset * probeDirection(e1, e2, k);
        int m = materialAt(start);
        if (uClutterRemoval && isSpike5(w0, w1, m, w3, w4)) m = nnMaterial(start);
        vec3 q;
        if (findSurface(start, m == cur ? -halfStep : halfStep, 5, 0.2, q)) {
            found[k] = q;
        } else {
            found[k] = surfacePos;
            ++failed;
        }
    }
    if (failed >= 2) return false;
    vec3 c = cross(found[1] - found[2], found[0] - found[2]);
    float l = length(c);
    if (!(l > 1e-8)) return false;
    n = c / l;
    if (dot(n, dir) > 0.0) n = -n;
    return true;
}
