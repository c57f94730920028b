#pragma once
// Byte order of stored data versus the host. Files name their byte order; the host decides
// whether a swap is needed, so the same code is right on either kind of machine.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>

namespace mvr::io {

inline constexpr bool kHostBigEndian = std::endian::native == std::endian::big;

inline void swapBytes(unsigned char* p, std::size_t itemSize, std::size_t count) {
    if (itemSize < 2) return;
    for (std::size_t i = 0; i < count; ++i, p += itemSize) std::reverse(p, p + itemSize);
}

// Copies `count` items of `itemSize` bytes into `dst` so they read as host values, given the
// byte order they are stored in.
inline void copyToHost(void* dst, const void* src, std::size_t itemSize, std::size_t count, bool storedBigEndian) {
    std::memcpy(dst, src, itemSize * count);
    if (storedBigEndian != kHostBigEndian) swapBytes(static_cast<unsigned char*>(dst), itemSize, count);
}

} // namespace mvr::io
