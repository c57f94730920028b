#pragma once
// XXH64 (Yann Collet's xxHash, 64-bit variant), streaming. Used for the index-cache key and for the
// integrity check of saved index files: fast enough to hash a whole volume on every cache lookup
// (several GB/s), and a published algorithm so keys are stable across compilers and releases.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace mvr::ann {

class ContentHash {
public:
    explicit ContentHash(std::uint64_t seed = 0) { reset(seed); }

    void reset(std::uint64_t seed = 0);
    void update(const void* data, std::size_t bytes);
    // Fixed-size values are hashed by their object representation (native little-endian layout).
    template <class T>
    void add(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        update(&value, sizeof(T));
    }
    // Strings are length-prefixed so that ("ab","c") and ("a","bc") differ.
    void addString(std::string_view s) {
        add(std::uint64_t(s.size()));
        update(s.data(), s.size());
    }
    std::uint64_t digest() const;

    static std::uint64_t of(const void* data, std::size_t bytes, std::uint64_t seed = 0) {
        ContentHash h(seed);
        h.update(data, bytes);
        return h.digest();
    }

private:
    std::uint64_t v_[4];
    std::uint64_t seed_ = 0;
    std::uint64_t total_ = 0;
    unsigned char buf_[32];
    std::size_t bufLen_ = 0;
};

} // namespace mvr::ann
