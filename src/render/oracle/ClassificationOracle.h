#pragma once
// The CPU oracles' own classification (src/render/oracle/README.md): a second, deliberately plain
// implementation of everything that turns a scene's transfer-function description and voxels into
// the tables the renderer samples — written from the TF model's documented meaning
// (core/TransferFunction.h, core/AlphaGradient.h, core/TfTextures.h, core/derived/VoxelTables.h,
// core/derived/MaterialCleanup.h, core/MarchingCubesTables.h), not from the production builders.
// It calls none of them: no rasterizeColorTf / rasterizeMaterialIds / rasterizeTransitions,
// premultipliedColorVolume, embeddingVolume, channelVolume, materialVolume, Embedding::normalized,
// Volume::unmaskedRange, removeIsolatedVoxels, TfRegion::contains or the TF detail helpers. Only
// the TF's stored description is read (regions, global alpha, the transition matrix's cells) and
// the voxels' raw values, mask and embedding coordinates.
//
// Everything is double precision. Where the GPU samples a float texture, the per-voxel tables are
// rounded to float once at the end (the texture format is part of what is modelled, so the oracle
// and the GPU classify the same interpolated value).
#include "core/Scene.h"
#include "core/TfTextures.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace mvr::oracle {

// The TF as a function of the normalised embedding position p ∈ [0,1]² (y up).
class TfOracle {
public:
    explicit TfOracle(const TransferFunction& tf);

    int regions() const { return int(tf_.regions().size()); }
    // Point in rectangle (both edges inclusive) or in polygon (even-odd, crossing number with the
    // half-open edge rule: an edge counts when exactly one end lies above p.y and it crosses
    // strictly right of p).
    bool inside(int region, const glm::dvec2& p) const;
    // The region's alpha gradient at p (1 when off; 0 outside the gradient image).
    double gradient(int region, const glm::dvec2& p) const;
    // Global alpha (when on) or the region's own alpha, times the gradient.
    double alpha(int region, const glm::dvec2& p) const;
    // Every containing region SourceOver in list order; straight RGBA, (0,0,0,0) where nothing is.
    glm::dvec4 colorAt(const glm::dvec2& p) const;
    // 1 + index of the last containing region, 0 = air.
    int materialAt(const glm::dvec2& p) const;
    // The matrix cell T[from][to] (row = previous material, column = current); transparent black
    // outside the matrix.
    glm::dvec4 transition(int from, int to) const;

private:
    const TransferFunction& tf_;
};

// Nearest lookup of a normalised coordinate in a table of `size` texels: texel ⌊u·size⌋, clamped
// to [0, size−1] (NaN → 0).
int nearestTexel(double u, int size);
// Centre of texel i of `size`.
inline double texelCentre(int i, int size) { return (i + 0.5) / size; }

// The colour TF as the GPU samples it: a size² grid of colorAt() at texel centres, stored
// premultiplied; sample() is GL_LINEAR with CLAMP_TO_EDGE on the premultiplied texels divided by
// the filtered alpha (straight RGBA, 0 where alpha is 0), nearest() the nearest texel (straight).
class ColorGrid {
public:
    ColorGrid(const TfOracle& tf, int size);
    int size() const { return size_; }
    glm::dvec4 premultiplied(int x, int row) const { return texels_[std::size_t(row) * std::size_t(size_) + std::size_t(x)]; }
    glm::dvec4 sample(double u, double v) const;
    glm::dvec4 nearest(double u, double v) const;

private:
    int size_;
    std::vector<glm::dvec4> texels_;
};

// The material IDs as the GPU samples them (nearest): materialAt() at texel centres.
class MaterialGrid {
public:
    MaterialGrid(const TfOracle& tf, int size);
    int size() const { return size_; }
    int at(int x, int row) const { return ids_[std::size_t(row) * std::size_t(size_) + std::size_t(x)]; }
    int lookup(double u, double v) const { return at(nearestTexel(u, size_), nearestTexel(v, size_)); }

private:
    int size_;
    std::vector<std::uint8_t> ids_;
};

// Voxel i's embedding point mapped to [0,1]² by the embedding's own bounds over all points
// (a constant axis maps to ½).
class NormalisedEmbedding {
public:
    explicit NormalisedEmbedding(const Embedding& e);
    glm::dvec2 at(std::int64_t i) const;

private:
    const Embedding& e_;
    double minX_, minY_, spanX_, spanY_;
};

// The same grids in the structs the material oracle keeps (plain copies, no production rasteriser).
MaterialIdImage toImage(const MaterialGrid& ids);
// T[from][to] at texel (x = to, y = from) of 256², transparent black outside the matrix.
TransitionImage transitionImage(const TfOracle& tf);

bool voxelMasked(const Volume& v, std::int64_t i);

// Premultiplied nearest colour per voxel (4 floats, x fastest); masked voxels transparent.
std::vector<float> voxelColors(const Volume& v, const Embedding& e, const ColorGrid& tf);
// (u·o, v·o, o, 0) per voxel, o = 0 for masked voxels.
std::vector<float> voxelEmbedding(const Volume& v, const Embedding& e);
// (x·o, o) per voxel for one channel.
std::vector<float> voxelChannel(const Volume& v, int channel);
// Min and max of one channel over the unmasked voxels (every voxel when none is unmasked).
glm::dvec2 channelRange(const Volume& v, int channel);
// Material per voxel (nearest lookup of its own position); masked voxels are air.
std::vector<std::uint8_t> voxelMaterials(const Volume& v, const Embedding& e, const MaterialGrid& ids);
// material-mc's clutter rule: a voxel whose material differs from every one of its face
// neighbours inside the volume takes their most frequent material (ties: lowest ID); reads the
// input only.
std::vector<std::uint8_t> withoutIsolatedVoxels(const std::vector<std::uint8_t>& ids, const glm::ivec3& size);

// Marching cubes from first principles (corner c of the cube is at offset mcCorner(c); corner
// order and edge numbering as in core/MarchingCubesTables.h).
glm::ivec3 mcCorner(int c);
std::array<int, 2> mcEdge(int e);
// Case index: bit c set when corner c's material differs from `current`.
int mcCase(const std::array<int, 8>& corners, int current);
// 12-bit mask of the edges whose two corners are on different sides in case `index`.
int mcCrossedEdges(int index);
// For a triangulation of one case (edge triples, −1 ends the list): the number of its triangles
// that the segment a → b crosses (Möller–Trumbore in double).
int mcSegmentCrossings(const std::array<std::int8_t, 16>& triangles, const glm::dvec3& a, const glm::dvec3& b);

} // namespace mvr::oracle
