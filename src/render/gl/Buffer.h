#pragma once

#include <glad/gl.h>

#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

namespace mvr::gl {

// An immutable-storage buffer object (glNamedBufferStorage), move-only; usable as SSBO, UBO,
// vertex, indirect, pixel-pack … buffer. `flags` are glBufferStorage's: GL_DYNAMIC_STORAGE_BIT
// (the default) allows upload(); GL_MAP_READ_BIT/GL_MAP_WRITE_BIT allow map(). Note that one
// SSBO binding may expose at most GlLimits::maxShaderStorageBlockSize bytes (128 MiB on
// llvmpipe): bind larger buffers in ranges.
class Buffer {
public:
    Buffer() = default;
    explicit Buffer(std::size_t bytes, const void* data = nullptr, GLbitfield flags = GL_DYNAMIC_STORAGE_BIT);
    template <class T>
        requires std::is_trivially_copyable_v<T>
    static Buffer fromSpan(std::span<const T> data, GLbitfield flags = GL_DYNAMIC_STORAGE_BIT) {
        return Buffer(data.size_bytes(), data.data(), flags);
    }
    template <class T>
        requires std::is_trivially_copyable_v<T>
    static Buffer fromVector(const std::vector<T>& data, GLbitfield flags = GL_DYNAMIC_STORAGE_BIT) {
        return fromSpan(std::span<const T>(data), flags);
    }

    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;
    ~Buffer();

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    std::size_t size() const { return size_; }
    GLbitfield flags() const { return flags_; }

    void upload(std::size_t offset, std::size_t bytes, const void* data);
    template <class T>
        requires std::is_trivially_copyable_v<T>
    void upload(std::span<const T> data, std::size_t offsetBytes = 0) {
        upload(offsetBytes, data.size_bytes(), data.data());
    }
    // Fills the whole buffer with zero bytes (no client-side copy).
    void clear();

    void download(std::size_t offset, std::size_t bytes, void* data) const;
    // `count` elements of T from `offsetBytes`; count = all that fit when omitted.
    template <class T>
        requires std::is_trivially_copyable_v<T>
    std::vector<T> download(std::size_t count = static_cast<std::size_t>(-1), std::size_t offsetBytes = 0) const {
        if (count == static_cast<std::size_t>(-1)) count = offsetBytes < size_ ? (size_ - offsetBytes) / sizeof(T) : 0;
        std::vector<T> out(count);
        download(offsetBytes, count * sizeof(T), out.data());
        return out;
    }

    // glMapNamedBufferRange; `access` needs bits the storage flags allow. Call unmap() before the
    // GPU uses the buffer again (unless mapped GL_MAP_PERSISTENT_BIT).
    void* map(std::size_t offset, std::size_t bytes, GLbitfield access);
    void unmap();

    void bind(GLenum target) const;
    void bindBase(GLenum target, GLuint index) const;
    void bindRange(GLenum target, GLuint index, std::size_t offset, std::size_t bytes) const;

private:
    void checkRange(const char* what, std::size_t offset, std::size_t bytes) const;

    GLuint id_ = 0;
    std::size_t size_ = 0;
    GLbitfield flags_ = 0;
};

} // namespace mvr::gl
