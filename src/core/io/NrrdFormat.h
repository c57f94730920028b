#pragma once
// NRRD volumes through Teem (.nrrd, .nhdr).
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <filesystem>

namespace mvr::io {

// The region only; raw-encoded data in one file is memory-mapped (io/MappedVolume.h), gzip / bzip2
// data in one file without a byte skip is decompressed once, keeping the region (io/StreamedVolume.h).
Volume readNrrdVolume(const std::filesystem::path& p, const VolumeRegion& region = {},
                   VolumeSize* fullSize = nullptr);
enum class NrrdDataEncoding { Raw, Gzip, Bzip2 };

// float32, attached data; components on axis 0 (kind "vector") when D > 1; spacing and origin as
// space directions / space origin of a 3-D space. Raw (the default, mappable) or compressed:
// "encoding: gzip" (zlib, gzip format) or "bzip2" (libbz2).
void writeNrrdVolume(const Volume& v, const std::filesystem::path& p, NrrdDataEncoding encoding = NrrdDataEncoding::Raw);

} // namespace mvr::io
