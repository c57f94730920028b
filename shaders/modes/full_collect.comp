// The GPU path of full-data sample collection (pipeline/SampleCollector, CPU twin
// pipeline/CpuSampleCollector): the D-dim data, premultiplied by the voxel weight o (0 masked,
// 1 otherwise), with o itself as channel D, lives in a brick atlas of RGBA32F bricks of W×H×Z
// texels (channel j in brick j/4, component j mod 4; render/FullDataAtlas). There are no guard
// voxels: the sample position is clamped to [½, size − ½] inside its brick, so the trilinear
// footprint never reaches a neighbouring brick (no bleeding between dimensions, docs/decisions.md D4), and
// the clamp gives exactly what CLAMP_TO_EDGE gives for a texture of its own.
// One invocation per sample; a sample finds its segment by binary search over the segments'
// output offsets. Output rows: D values (divided by o; 0 where o = 0) and o.
#include "common/full_rays.glsl"

layout(local_size_x = 64) in;

struct Segment {
    vec4 entry; // xyz: entry point of the ray; w: step
    vec4 dir;   // xyz: direction
    ivec4 info; // x: first sample index on the ray, y: count, z: output row of its first sample (in this dispatch)
};

layout(std430, binding = 0) readonly buffer Segments { Segment segments[]; };
layout(std430, binding = 1) writeonly buffer Output { float outRows[]; };

uniform sampler3D uAtlas;
uniform vec3 uVolumeSize;
uniform vec3 uAtlasSize;  // texels
uniform ivec3 uBrickGrid; // bricks per axis
uniform int uBricks;
uniform int uDims;
uniform uint uSegmentCount;
uniform uint uRowCount;

void main() {
    uint row = linearInvocation();
    if (row >= uRowCount) return;
    uint lo = 0u, hi = uSegmentCount - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (uint(segments[mid].info.z) <= row) lo = mid; else hi = mid - 1u;
    }
    Segment s = segments[lo];
    int i = s.info.x + int(row - uint(s.info.z));
    vec3 p = s.entry.xyz + (float(i) * s.entry.w) * s.dir.xyz;
    vec3 q = clamp(p, vec3(0.5), uVolumeSize - 0.5);
    uint base = row * uint(uDims + 1);
    // Channel D (the weight o) first: the values are divided by it.
    int ob = uDims / 4;
    ivec3 og = ivec3(ob % uBrickGrid.x, (ob / uBrickGrid.x) % uBrickGrid.y, ob / (uBrickGrid.x * uBrickGrid.y));
    float o = texture(uAtlas, (vec3(og) * uVolumeSize + q) / uAtlasSize)[uDims % 4];
    float inv = o > 0.0 ? 1.0 / o : 0.0;
    for (int b = 0; b < uBricks; ++b) {
        ivec3 g = ivec3(b % uBrickGrid.x, (b / uBrickGrid.x) % uBrickGrid.y, b / (uBrickGrid.x * uBrickGrid.y));
        vec4 t = texture(uAtlas, (vec3(g) * uVolumeSize + q) / uAtlasSize);
        for (int c = 0; c < 4; ++c) {
            int j = b * 4 + c;
            if (j < uDims) outRows[base + uint(j)] = t[c] * inv;
        }
    }
    outRows[base + uint(uDims)] = o;
}
