#pragma once
// Volume values straight from an uncompressed file: a read-only memory mapping instead of a copy,
// and a region (VolumeRegion) read from the mapping row by row instead of a whole-file buffer.
//
// A reader that has validated its header describes where the values lie (DiskLayout); then
//   - the whole volume, stored as float32 in host byte order, component axis fastest (the Volume's
//     own layout) at a 4-byte aligned offset: the Volume's values ARE the mapping (no copy; its
//     pages are file-backed, given back after validation and read again when touched);
//   - anything else (another scalar type or byte order, the component axis slowest, a region, a
//     reduction factor): the voxels of the region are decoded from the mapping into the Volume,
//     so only the rows of the region are read and no full-size buffer is made.
// The file must not change while a volume maps it (as for any mapped file: a file truncated
// under a mapping faults on access).
#include "core/Volume.h"
#include "core/VolumeRegion.h"
#include "core/io/ScalarDecode.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mvr::io {

struct DiskLayout {
    std::filesystem::path file;  // where the values are (the header's own file, or a detached one)
    std::uint64_t offset = 0;    // of the first value
    ScalarType type{'f', 4};
    bool bigEndian = false;
    VolumeSize size;
    int dims = 1;
    bool componentsLast = false; // values[k][z][y][x] (NIfTI 4-D, NRRD with the vector axis last)
    glm::dvec3 spacing{1.0}, origin{0.0};
    std::vector<std::string> names;
    std::string source;          // the file named in errors and Volume::source

    std::uint64_t bytes() const { return std::uint64_t(size.voxels()) * std::uint64_t(dims) * std::uint64_t(type.size); }
};

class MappedFile;

// `count` float32 values in host byte order at `offset` (4-byte aligned) of a mapping, as storage
// that keeps the mapping alive (a mapped Volume's values, a mapped core/Embedding's positions).
std::shared_ptr<const VolumeStorage> mappedFloats(std::shared_ptr<const MappedFile> file, std::uint64_t offset,
                                                  std::size_t count);

// True when the whole volume can be the mapping itself.
bool mapsWithoutCopy(const DiskLayout& l);

// The region of the volume the layout describes (VolumeRegion{} = all of it), with its spacing,
// origin and names as extractRegion gives them. Throws InputError naming l.source for a file
// shorter than offset + bytes, a region outside the volume, NaN/Inf in what is read.
Volume loadMapped(const DiskLayout& l, const VolumeRegion& region = {});

// The spacing, origin and names of `l` as the region `r` of it has them (as extractRegion gives them).
void applyRegionMetadata(Volume& v, const DiskLayout& l, const VolumeRegion& r);
// The Volume of the region's decoded values (`out` voxels of l.dims), named after l.source and the
// region, with the region's metadata.
Volume regionVolume(const DiskLayout& l, const VolumeRegion& region, VolumeSize out, std::vector<float> values);

// Set MVR_NO_MMAP=1 to read into RAM instead (the readers' previous path, for comparisons): no
// mapping of volumes or embeddings, and compressed volumes read whole by the previous path (Teem's
// inflate for NRRD, the whole-file read for .nii.gz), then cropped, instead of io/StreamedVolume.h.
bool mappingDisabled();

} // namespace mvr::io
