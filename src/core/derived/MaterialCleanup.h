#pragma once
// Clutter removal on the voxel grid for `material-mc` (docs/decisions.md D14: clutter removal in
// every material mode). The per-ray spike rules (K4) need samples along the ray; the marching-cubes mode
// classifies cells from voxel corners, so its clutter is an isolated voxel: one whose material
// differs from every face neighbour inside the volume. Such a voxel takes the most frequent
// material of those neighbours (ties to the lowest ID); every other voxel is unchanged. The rule
// reads the input only (one pass, order independent, deterministic).
#include "core/Volume.h"

#include <cstdint>
#include <vector>

namespace mvr {

// ids: one material per voxel, x fastest; throws std::invalid_argument for a size mismatch.
std::vector<std::uint8_t> removeIsolatedVoxels(const std::vector<std::uint8_t>& ids, VolumeSize size);

} // namespace mvr
