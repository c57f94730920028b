#pragma once
// Volume values from a sequential stream — a gzip or bzip2 decompressor's output (NRRD's gzip /
// bzip2 encodings, core/io/NrrdFormat.cpp; .nii.gz, core/io/NiftiFormat.cpp) — decoded chunk by
// chunk straight into the Volume's values, keeping only the region's rows (VolumeRegion). The data
// is decompressed once, and what is held is the region's values plus one fixed chunk buffer
// (kStreamChunkBytes), never the whole file: the streamed counterpart of io/MappedVolume.h.
#include "core/Volume.h"
#include "core/VolumeRegion.h"
#include "core/io/MappedVolume.h"

#include <cstddef>
#include <cstdint>

namespace mvr::io {

// The decompressed data, in order. A format's stream names its own errors.
class ByteStream {
public:
    virtual ~ByteStream() = default;
    // Up to n bytes into dst; fewer only at the end of the data. Throws InputError for corrupt data.
    virtual std::size_t read(unsigned char* dst, std::size_t n) = 0;
    // The data ended after `got` of the `need` bytes the layout needs: throws the format's InputError.
    [[noreturn]] virtual void shortData(std::uint64_t got, std::uint64_t need) = 0;
    // After the last value: checks what follows where the format can (a gzip trailer's CRC).
    virtual void finish() {}

protected:
    // Reads on and discards up to `limit` bytes or to the end of the stream (to reach a trailer).
    void readPast(std::uint64_t limit);
};

// NIfTI's scl_slope / scl_inter: values decoded through double, scaled when `scaled`, then
// converted to float saturating (io/ScalarDecode.h), as the whole-file NIfTI path does.
struct ValueScale {
    bool scaled = false;
    double slope = 1.0, inter = 0.0;
};

// The bytes of the largest read into the chunk buffer (whole voxels, at least one).
constexpr std::size_t kStreamChunkBytes = std::size_t(1) << 20;

// The region of the volume `l` describes (its type, byte order, size, dims, component order,
// metadata and source; file and offset are the stream's business), read from `in`: every byte of
// the data is read (decompressed) once, only the region's values are kept. `scale` null: decoded
// straight to float (io/ScalarDecode.h decodeToFloat). Throws InputError as loadMapped does, and
// whatever `in` throws (a short or corrupt stream).
Volume loadStreamed(const DiskLayout& l, ByteStream& in, const VolumeRegion& region = {}, const ValueScale* scale = nullptr);

} // namespace mvr::io
