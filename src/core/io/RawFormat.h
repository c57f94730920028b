#pragma once
// Headerless volume data described by a JSON sidecar "<file>.json" (see VolumeIO.h).
#include "core/Volume.h"

#include <filesystem>

namespace mvr::io {

std::filesystem::path rawSidecarPath(const std::filesystem::path& data);
Volume readRawVolume(const std::filesystem::path& p);
// float32 little-endian data plus its sidecar (size, dims, dtype, endian, spacing, origin, dim_names).
void writeRawVolume(const Volume& v, const std::filesystem::path& p);

} // namespace mvr::io
