#include "core/io/ScalarDecode.h"

#include "core/io/ByteOrder.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace mvr::io {

namespace {

// IEEE 754 binary16 to float (NumPy's float16), including subnormals, Inf and NaN.
float halfToFloat(std::uint16_t h) {
    const std::uint32_t sign = (h >> 15) & 1u, exp = (h >> 10) & 0x1fu, mant = h & 0x3ffu;
    float v;
    if (exp == 0) v = std::ldexp(float(mant), -24);
    else if (exp == 31) v = mant ? std::nanf("") : INFINITY;
    else v = std::ldexp(float(mant | 0x400u), int(exp) - 25);
    return sign ? -v : v;
}

template <class Out, class T> Out convert(T v) {
    if constexpr (std::is_same_v<T, double> && std::is_same_v<Out, float>) return toFloatSaturating(v);
    else return Out(v);
}

template <class T> T load(const unsigned char* p, bool bigEndian) {
    T v;
    copyToHost(&v, p, sizeof(T), 1, bigEndian);
    return v;
}

template <class T, class Out> void decodeAs(bool bigEndian, const unsigned char* src, std::size_t count, Out* dst) {
    if (bigEndian == kHostBigEndian) {
        for (std::size_t i = 0; i < count; ++i) {
            T v;
            std::memcpy(&v, src + i * sizeof(T), sizeof(T));
            dst[i] = convert<Out>(v);
        }
    } else {
        for (std::size_t i = 0; i < count; ++i) dst[i] = convert<Out>(load<T>(src + i * sizeof(T), bigEndian));
    }
}

template <class Out> void decode(ScalarType t, bool be, const unsigned char* src, std::size_t count, Out* dst) {
    switch (t.kind) {
    case 'f':
        if (t.size == 4) return decodeAs<float>(be, src, count, dst);
        if (t.size == 8) return decodeAs<double>(be, src, count, dst);
        if (t.size == 2) {
            for (std::size_t i = 0; i < count; ++i) dst[i] = Out(halfToFloat(load<std::uint16_t>(src + 2 * i, be)));
            return;
        }
        break;
    case 'i':
        if (t.size == 1) return decodeAs<std::int8_t>(be, src, count, dst);
        if (t.size == 2) return decodeAs<std::int16_t>(be, src, count, dst);
        if (t.size == 4) return decodeAs<std::int32_t>(be, src, count, dst);
        if (t.size == 8) return decodeAs<std::int64_t>(be, src, count, dst);
        break;
    case 'u':
        if (t.size == 1) return decodeAs<std::uint8_t>(be, src, count, dst);
        if (t.size == 2) return decodeAs<std::uint16_t>(be, src, count, dst);
        if (t.size == 4) return decodeAs<std::uint32_t>(be, src, count, dst);
        if (t.size == 8) return decodeAs<std::uint64_t>(be, src, count, dst);
        break;
    case 'b':
        if (t.size == 1) {
            for (std::size_t i = 0; i < count; ++i) dst[i] = src[i] ? Out(1) : Out(0);
            return;
        }
        break;
    default: break;
    }
    // Callers check isSupported(); reaching here is a programming error, not bad input.
    for (std::size_t i = 0; i < count; ++i) dst[i] = Out(NAN);
}

} // namespace

bool isSupported(ScalarType t) {
    switch (t.kind) {
    case 'f': return t.size == 2 || t.size == 4 || t.size == 8;
    case 'i':
    case 'u': return t.size == 1 || t.size == 2 || t.size == 4 || t.size == 8;
    case 'b': return t.size == 1;
    default: return false;
    }
}

std::optional<ScalarType> scalarTypeFromName(const std::string& name) {
    if (name == "float32") return ScalarType{'f', 4};
    if (name == "float64") return ScalarType{'f', 8};
    if (name == "uint8") return ScalarType{'u', 1};
    if (name == "uint16") return ScalarType{'u', 2};
    if (name == "uint32") return ScalarType{'u', 4};
    if (name == "int16") return ScalarType{'i', 2};
    if (name == "int32") return ScalarType{'i', 4};
    return std::nullopt;
}

float toFloatSaturating(double v) {
    if (v > double(std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
    if (v < double(std::numeric_limits<float>::lowest())) return -std::numeric_limits<float>::infinity();
    return float(v);
}

std::string scalarTypeName(ScalarType t) {
    switch (t.kind) {
    case 'f': return "float" + std::to_string(8 * t.size);
    case 'i': return "int" + std::to_string(8 * t.size);
    case 'u': return "uint" + std::to_string(8 * t.size);
    case 'b': return "bool";
    default: return std::string(1, t.kind) + std::to_string(t.size);
    }
}

void decodeToFloat(ScalarType t, bool bigEndian, const unsigned char* src, std::size_t count, float* dst) {
    decode(t, bigEndian, src, count, dst);
}

void decodeToDouble(ScalarType t, bool bigEndian, const unsigned char* src, std::size_t count, double* dst) {
    decode(t, bigEndian, src, count, dst);
}

double decodeOne(ScalarType t, bool bigEndian, const unsigned char* src) {
    double d;
    decode(t, bigEndian, src, 1, &d);
    return d;
}

} // namespace mvr::io
