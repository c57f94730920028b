#pragma once
// NIfTI-1/-2 volumes through nifticlib (.nii, .nii.gz).
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <filesystem>

namespace mvr::io {

// The region only; uncompressed, unscaled data is memory-mapped (io/MappedVolume.h).
Volume readNiftiVolume(const std::filesystem::path& p, const VolumeRegion& region = {},
                   VolumeSize* fullSize = nullptr);
// float32, 3-D (D = 1) or 4-D X,Y,Z,D. NIfTI-1 (NIfTI-2 only if an extent exceeds NIfTI-1's
// 16-bit dim). Spacing and origin are stored as float32 in NIfTI-1, so they round-trip exactly
// only when float-representable. ".gz" paths are gzip-compressed.
void writeNiftiVolume(const Volume& v, const std::filesystem::path& p);

} // namespace mvr::io
