#pragma once
// Volume files. Formats (chosen by extension unless given):
//   .nii / .nii.gz  NIfTI-1/2, 3-D (D = 1) or 4-D X,Y,Z,D (also 5-D with dim4 = 1 and D in dim5)
//   .nrrd / .nhdr   NRRD, scalar 3-D or 4-D with the component axis first (fastest) or last
//   .raw / .bin     headerless array plus a JSON sidecar "<file>.json":
//                   {"size":[W,H,Z], "dims":D, "dtype":"float32|float64|uint8|uint16|int16|int32|uint32",
//                    "endian":"little|big", "spacing":[..], "origin":[..], "dim_names":[..]} (last three optional)
// Every reader validates the header, the file length against W·H·Z·D·sizeof(dtype), overflow and
// NaN/Inf, and throws InputError naming the file, the field and what was expected.
// Writers write to a temporary file beside the target and rename it, so a failed write leaves nothing.
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace mvr::io {

enum class VolumeFormat { Auto, Nifti, Nrrd, Raw };

VolumeFormat volumeFormatFromPath(const std::filesystem::path& p); // throws InputError if unknown
Volume readVolume(const std::filesystem::path& p, VolumeFormat f = VolumeFormat::Auto);
// Only `region` of the volume (extractRegion of the whole read, without reading the whole file
// where the format allows: uncompressed raw, NIfTI and NRRD are memory-mapped and only the
// region's rows are read, io/MappedVolume.h; gzip/bzip2 NRRD and .nii.gz are decompressed once as
// a stream and only the region's rows kept, io/StreamedVolume.h — except NRRD data in several files
// or with a byte skip, decompressed whole by Teem, then cropped).
// `fullSize` (if given) receives the size of the whole volume in the file.
Volume readVolume(const std::filesystem::path& p, const VolumeRegion& region, VolumeFormat f = VolumeFormat::Auto,
                  VolumeSize* fullSize = nullptr);
void writeVolume(const Volume& v, const std::filesystem::path& p, VolumeFormat f = VolumeFormat::Auto);

// A per-voxel mask: .npy (bool/uint8/any integer/float, shape (N,) or (Z,Y,X)) or any volume file
// with D = 1. Nonzero = masked. Throws InputError if its voxel count differs from `expected`.
std::vector<std::uint8_t> readMask(const std::filesystem::path& p, VolumeSize expected);
void writeMaskNpy(const std::vector<std::uint8_t>& mask, VolumeSize size, const std::filesystem::path& p);

} // namespace mvr::io
