#pragma once
// Headerless volume data described by a JSON sidecar "<file>.json" (see VolumeIO.h).
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <filesystem>

namespace mvr::io {

std::filesystem::path rawSidecarPath(const std::filesystem::path& data);
// The region only (io/MappedVolume.h: the data is memory-mapped, float32 little-endian without a copy).
Volume readRawVolume(const std::filesystem::path& p, const VolumeRegion& region = {},
                   VolumeSize* fullSize = nullptr);
// float32 little-endian data plus its sidecar (size, dims, dtype, endian, spacing, origin, dim_names).
void writeRawVolume(const Volume& v, const std::filesystem::path& p);

} // namespace mvr::io
