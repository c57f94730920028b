#pragma once
// Multi-material SurfaceNets on the material-ID volume: the derived resource of the
// `material-surfacenets` mode (src/render/README.md, "material-surfacenets"). It is a pure
// function of the per-voxel material IDs, so the renderer keys it by the material volume's
// revision and rebuilds it only when the material assignment changes.
//
// Geometry. The cubes are the dual cells of material-mc: cube c has the voxel centres c … c + 1 as
// corners and spans [c + ½, c + 1½]; c runs over −1 … size − 1 per axis (the cubes that touch the
// volume [0, size]), corner voxels outside the volume are clamped to its border as every material
// mode does. An edge of a cube joins two face-adjacent voxel centres; it is *crossed* when their
// materials differ and its line lies inside the volume. A cube with a crossed edge is a surface
// cube and holds one vertex:
//  * start: the mean of its crossed edges' midpoints (material IDs are categorical: no
//    interpolation weights); along an axis where the cube is a boundary cube (c = −1 or size − 1)
//    the vertex is pinned to the volume face, so surfaces reach the volume's border like
//    material-mc's clamped cells;
//  * then `smoothing` Jacobi iterations: each vertex moves halfway to the mean of its linked
//    vertices (the cubes beside it in the quads of its crossed edges; halfway, because the links
//    form a bipartite graph on which a full step would not damp alternating offsets), clamped to
//    its cube ∩ the volume (a vertex never leaves its cube) and pinned on boundary axes.
// Connectivity: edge k of a cube (bits 0..11) is axis a = k / 4 with offsets (k & 1) along
// b = (a + 1) % 3 and ((k >> 1) & 1) along c = (a + 2) % 3; bit k is set when that edge is crossed.
// The quad of a crossed edge with low voxel v joins the vertices of the four cubes around it in the
// order v − e_b − e_c, v − e_c, v, v − e_b (counter-clockwise about +e_a) and is split into the
// triangles (0, 1, 2) and (0, 2, 3) (always this diagonal: the split is deterministic and the same
// on the GPU); it separates the materials of voxel v (the low side) and v + e_a (the high side).
// Per vertex a unit normal: the sum of the vector areas of its quads, each oriented towards its
// higher material ID, normalised (zero when they cancel), rounded to half precision (the GPU's
// RGBA16F texture holds exactly these values).
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace mvr {

inline constexpr int kSurfaceNetMaxSmoothing = 64;
// The most the two surface textures may take together (a larger volume is an error, not a crash).
inline constexpr std::int64_t kSurfaceNetMaxBytes = std::int64_t(4) << 30;

struct SurfaceNet {
    VolumeSize volume{0, 0, 0};
    glm::ivec3 cells{0};         // volume + 1 per axis; texel t holds cube t − 1
    std::vector<float> vertices; // 4 per cube: x, y, z (voxel units), 12-bit crossed-edge pattern (0: no vertex)
    std::vector<float> normals;  // 4 per cube: unit normal (half-precision values) or 0, then 0
    std::int64_t surfaceCubes = 0;
    int smoothing = 0;

    std::int64_t cubeCount() const { return std::int64_t(cells.x) * cells.y * cells.z; }
    // Texel index of cube c (c in [−1, size − 1]).
    std::int64_t index(const glm::ivec3& c) const {
        return (c.x + 1) + std::int64_t(cells.x) * ((c.y + 1) + std::int64_t(cells.y) * (c.z + 1));
    }
    int pattern(const glm::ivec3& c) const { return int(vertices[std::size_t(4 * index(c) + 3)]); }
    glm::vec3 vertex(const glm::ivec3& c) const;
    glm::vec3 normal(const glm::ivec3& c) const;
    // Bytes of the two GPU textures (RGBA32F vertices + pattern, RGBA16F normals).
    std::int64_t gpuBytes() const { return cubeCount() * 24; }
};

// Bytes the two surface textures of a volume would take.
std::int64_t surfaceNetBytes(VolumeSize size);

// ids: one material per voxel, x fastest. Throws std::invalid_argument for a size mismatch or a
// smoothing count outside [0, kSurfaceNetMaxSmoothing], InputError for a volume whose textures
// would exceed kSurfaceNetMaxBytes.
SurfaceNet extractSurfaceNet(const std::vector<std::uint8_t>& ids, VolumeSize size, int smoothing);

namespace surfacenet {

// Axis, low voxel and the ring of cubes of edge k of cube c (see above).
inline int edgeAxis(int k) { return k >> 2; }
glm::ivec3 edgeLowVoxel(const glm::ivec3& cube, int k);
std::array<glm::ivec3, 4> quadCubes(const glm::ivec3& lowVoxel, int axis);
// The materials the quad of edge k of cube c separates: {low side, high side}.
std::array<int, 2> faceMaterials(const std::vector<std::uint8_t>& ids, VolumeSize size, const glm::ivec3& cube,
                                 int k);

} // namespace surfacenet

} // namespace mvr
