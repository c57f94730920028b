#pragma once
// Converts stored scalars (any supported kind, size and byte order) to float or double.
// Shared by the .npy and raw readers so both accept the same numeric types the same way.
#include <cstddef>
#include <optional>
#include <string>

namespace mvr::io {

struct ScalarType {
    char kind = 'f'; // 'f' float, 'i' signed, 'u' unsigned, 'b' bool
    int size = 4;    // bytes per item
    bool operator==(const ScalarType&) const = default;
};

// True for the combinations the decoders handle: f2/f4/f8, i1..i8, u1..u8, b1.
bool isSupported(ScalarType t);

// Raw-sidecar names ("float32", "uint16", ...) to types and back. Unknown names give nullopt.
std::optional<ScalarType> scalarTypeFromName(const std::string& name);
std::string scalarTypeName(ScalarType t);

// double → float outside float's range is undefined behaviour in C++; this gives ±Inf instead,
// which the finiteness checks downstream then report. NaN stays NaN.
float toFloatSaturating(double v);

// Decodes `count` items from `src` into `dst`. `t` must be supported.
void decodeToFloat(ScalarType t, bool bigEndian, const unsigned char* src, std::size_t count, float* dst);
void decodeToDouble(ScalarType t, bool bigEndian, const unsigned char* src, std::size_t count, double* dst);
double decodeOne(ScalarType t, bool bigEndian, const unsigned char* src);

} // namespace mvr::io
