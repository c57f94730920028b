// Amanatides–Woo traversal of a unit grid whose cell boundaries lie at integer + offset
// (offset 0: voxels, material-nn; offset ½: the dual grid of marching-cubes cells, material-mc).
// Distances t are measured from the ray's entry point p0 along the unit direction. Boundaries
// closer than kDdaMinSegment to each other are crossed together (a ray through an edge or corner
// steps diagonally instead of visiting a zero-length neighbour), and a sliver shorter than that
// at the ray's end is merged into the last cell, so no cell is ever entered for a length that
// rounding alone decides. Needs common/ray_setup.glsl (kParallelEps). Mirrored by the oracle.
const float kDdaMinSegment = 1e-4;
const float kDdaFar = 3.0e38;

struct Dda {
    ivec3 cell;    // current cell index (cell i spans [i + offset, i + 1 + offset])
    ivec3 stepDir; // ±1, 0 for an axis the ray is parallel to
    vec3 tNext;    // distance to the next boundary per axis
    vec3 tDelta;   // distance between boundaries per axis
    float t;       // start of the current cell's segment
    float len;     // ray length (tExit − tEnter)
    int axis;      // axis of the boundary through which the current cell was entered, −1 = first cell
};

void ddaInit(out Dda d, vec3 p0, vec3 dir, float len, float offset) {
    d.t = 0.0;
    d.len = len;
    d.axis = -1;
    for (int i = 0; i < 3; ++i) {
        float x = p0[i] - offset;
        if (abs(dir[i]) < kParallelEps) {
            d.cell[i] = int(floor(x));
            d.stepDir[i] = 0;
            d.tNext[i] = kDdaFar;
            d.tDelta[i] = kDdaFar;
        } else if (dir[i] > 0.0) {
            float c = floor(x);
            d.cell[i] = int(c);
            d.stepDir[i] = 1;
            d.tDelta[i] = 1.0 / dir[i];
            d.tNext[i] = (c + 1.0 - x) / dir[i];
        } else {
            float c = ceil(x) - 1.0;
            d.cell[i] = int(c);
            d.stepDir[i] = -1;
            d.tDelta[i] = -1.0 / dir[i];
            d.tNext[i] = (c - x) / dir[i];
        }
        if (d.tNext[i] < kDdaMinSegment) {
            d.cell[i] += d.stepDir[i];
            d.tNext[i] += d.tDelta[i];
        }
    }
}

// End of the current cell's segment (= len for the last cell).
float ddaSegmentEnd(Dda d) {
    float tn = min(d.tNext.x, min(d.tNext.y, d.tNext.z));
    return tn >= d.len - kDdaMinSegment ? d.len : tn;
}

// Moves to the next cell (call only when ddaSegmentEnd(d) < d.len).
void ddaAdvance(inout Dda d) {
    float tn = min(d.tNext.x, min(d.tNext.y, d.tNext.z));
    d.axis = d.tNext.x <= tn ? 0 : (d.tNext.y <= tn ? 1 : 2);
    for (int i = 0; i < 3; ++i) {
        if (d.tNext[i] <= tn + kDdaMinSegment) {
            d.cell[i] += d.stepDir[i];
            d.tNext[i] += d.tDelta[i];
        }
    }
    d.t = tn;
}

// Unit normal of the boundary through which the current cell was entered, facing the viewer
// (opposite to the step direction); `fallback` for the first cell.
vec3 ddaFaceNormal(Dda d, vec3 fallback) {
    if (d.axis < 0) return fallback;
    vec3 n = vec3(0.0);
    n[d.axis] = -float(d.stepDir[d.axis]);
    return n;
}

// Upper bound of the cells a ray visits in a W×H×Z grid (a loop guard, never reached).
int ddaMaxCells() {
    return int(uVolumeSize.x + uVolumeSize.y + uVolumeSize.z) + 8;
}
