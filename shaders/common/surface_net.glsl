// The SurfaceNets surface of material-surfacenets (core/derived/SurfaceNets.h has the geometry):
// one texel per dual cube c ∈ [−1, size − 1]³ at c + 1 — xyz the cube's vertex in voxel units and
// w its 12-bit crossed-edge pattern (0: no vertex, no surface in the cube) — and the vertex normals.
// Edge k of a cube: axis a = k / 4, offsets (k & 1) along (a + 1) % 3 and ((k >> 1) & 1) along
// (a + 2) % 3 from the cube's low corner; its quad joins the vertices of the cubes v − e_b − e_c,
// v − e_c, v, v − e_b (v = the edge's low voxel), split into triangles (0, 1, 2) and (0, 2, 3), and
// separates voxel v's material (low side) from voxel v + e_a's (high side).
// Needs common/ray_setup.glsl (uVolumeSize). Mirrored by render/MaterialReferenceSurfaceNets.cpp.
uniform sampler3D uSnVertices; // RGBA32F: vertex xyz, pattern
uniform sampler3D uSnNormals;  // RGBA16F: vertex normal xyz (towards the higher material ID; 0 = none)

ivec3 snTexel(ivec3 cube) {
    return clamp(cube + 1, ivec3(0), ivec3(uVolumeSize));
}

int snPattern(ivec3 cube) {
    return int(texelFetch(uSnVertices, snTexel(cube), 0).w);
}

vec3 snVertex(ivec3 cube) {
    return texelFetch(uSnVertices, snTexel(cube), 0).xyz;
}

vec3 snNormal(ivec3 cube) {
    return texelFetch(uSnNormals, snTexel(cube), 0).xyz;
}

ivec3 snAxisUnit(int a) {
    return ivec3(a == 0 ? 1 : 0, a == 1 ? 1 : 0, a == 2 ? 1 : 0);
}

ivec3 snEdgeLowVoxel(ivec3 cube, int k) {
    int a = k >> 2;
    return cube + (k & 1) * snAxisUnit((a + 1) % 3) + ((k >> 1) & 1) * snAxisUnit((a + 2) % 3);
}

// The cube of ring position j (0..3) around the edge of axis a with low voxel v.
ivec3 snRingCube(ivec3 v, int a, int j) {
    ivec3 eb = snAxisUnit((a + 1) % 3), ec = snAxisUnit((a + 2) % 3);
    if (j == 0) return v - eb - ec;
    if (j == 1) return v - ec;
    if (j == 2) return v;
    return v - eb;
}

// Ring positions of triangle tri's corners (0: 0,1,2; 1: 0,2,3).
ivec3 snTriangleRing(int tri) {
    return tri == 0 ? ivec3(0, 1, 2) : ivec3(0, 2, 3);
}
