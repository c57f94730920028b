#pragma once
// CPU derivations of per-voxel tables that the renderer uploads as 3-D textures and the CPU
// oracle samples. Each is a pure function of its inputs, so a cache can key it by revisions.
#include "core/Embedding.h"
#include "core/TfTextures.h"
#include "core/Volume.h"

#include <cstdint>
#include <vector>

namespace mvr {

// Premultiplied RGBA per voxel: the colour-TF texel at the voxel's normalised embedding position
// (nearest, texelIndex); masked voxels are (0,0,0,0). Layout: 4 floats per voxel, x fastest.
std::vector<float> premultipliedColorVolume(const Volume& v, const Embedding& e, const ColorTfImage& tf);

// (u·o, v·o, o, 0) per voxel with o = 0 for masked voxels, 1 otherwise (4 floats per voxel).
std::vector<float> embeddingVolume(const Volume& v, const Embedding& e);

// (x·o, o) per voxel for one channel x, o = 0 for masked voxels, 1 otherwise (2 floats per voxel):
// filtered trilinearly, x·o / o is the unmasked corners' mean and o < ½ is air (the `embedded`
// mode's rule), so MIP neither shows masked voxels nor lets them drag their neighbours.
// x is multiplied by channelScale(v, channel): 1 for ordinary values, else the power of two that
// brings the channel's largest magnitude into [1, 2) — a GPU flushes denormals (×1e-40 data) to
// zero and overflows on (max − min) of ±FLT_MAX data; a power of two is exact, so min/max scaled
// by it give the unscaled image. Users of the table scale the channel's range the same way.
std::vector<float> channelVolume(const Volume& v, int channel);
double channelScale(const Volume& v, int channel);

// The same three tables for the voxels [first, first + count) only (v in x-fastest order), written
// to out (4, 4 and 2 floats per voxel): the renderer fills and uploads a table slab by slab into its
// texture, so the whole table is never held on the CPU next to the texture. The whole-volume
// functions above are these over all voxels, so both give the same values.
void premultipliedColorVoxels(const Volume& v, const Embedding& e, const ColorTfImage& tf, std::int64_t first,
                              std::int64_t count, float* out);
void embeddingVoxels(const Volume& v, const Embedding& e, std::int64_t first, std::int64_t count, float* out);
void channelVoxels(const Volume& v, int channel, std::int64_t first, std::int64_t count, float* out);

// Material ID per voxel (uint8): the material-ID texel at the voxel's embedding position; masked → 0.
std::vector<std::uint8_t> materialVolume(const Volume& v, const Embedding& e, const MaterialIdImage& ids);

} // namespace mvr
