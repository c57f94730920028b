#pragma once
// NRRD volumes through Teem (.nrrd, .nhdr).
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <filesystem>

namespace mvr::io {

// The region only; raw-encoded data in one file is memory-mapped (io/MappedVolume.h).
Volume readNrrdVolume(const std::filesystem::path& p, const VolumeRegion& region = {},
                   VolumeSize* fullSize = nullptr);
// float32, raw encoding, attached data; components on axis 0 (kind "vector") when D > 1;
// spacing and origin as space directions / space origin of a 3-D space.
void writeNrrdVolume(const Volume& v, const std::filesystem::path& p);

} // namespace mvr::io
