#pragma once
// Minimal, validating reader/writer of NumPy .npy files (format versions 1.0, 2.0, 3.0).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mvr::io {

struct NpyArray {
    char kind = 'f';          // 'f' float, 'i' signed, 'u' unsigned, 'b' bool
    int itemSize = 4;         // bytes per element
    bool bigEndian = false;
    std::vector<std::int64_t> shape;
    std::vector<unsigned char> data; // raw bytes, C order, as stored
    std::int64_t count() const;
    // Element i converted to double (handles endianness and all supported dtypes).
    double value(std::int64_t i) const;
};

// The header of a .npy file, validated, with the file's length checked against it: where the
// C-order data starts (a reader may map it, io/EmbeddingIO.cpp).
struct NpyHeader {
    char kind = 'f';
    int itemSize = 4;
    bool bigEndian = false;
    std::vector<std::int64_t> shape;
    std::uint64_t dataOffset = 0;
    std::int64_t count() const;
};

NpyHeader readNpyHeader(const std::filesystem::path& p);
NpyArray readNpy(const std::filesystem::path& p);
void writeNpyFloat32(const std::filesystem::path& p, const float* data, const std::vector<std::int64_t>& shape);
void writeNpyUint8(const std::filesystem::path& p, const std::uint8_t* data, const std::vector<std::int64_t>& shape);

} // namespace mvr::io
