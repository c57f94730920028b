#pragma once

#include <glad/gl.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace mvr::gl {

// What a sized internal format holds; picks the client format/type for typed transfers.
struct TextureFormatInfo {
    enum class Kind { Float, Normalized, UnsignedInt, SignedInt, Depth };
    int channels = 0;
    Kind kind = Kind::Float;
    bool isInteger() const { return kind == Kind::UnsignedInt || kind == Kind::SignedInt; }
};

// Throws GlError for formats outside the table (use the untyped upload/download for those).
TextureFormatInfo textureFormatInfo(GLenum internalFormat);

// Component types accepted by the typed transfers.
template <class T>
concept TexelComponent = std::is_same_v<T, float> || std::is_same_v<T, std::uint8_t> ||
                         std::is_same_v<T, std::int8_t> || std::is_same_v<T, std::uint16_t> ||
                         std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint32_t> ||
                         std::is_same_v<T, std::int32_t>;

// An immutable-storage 2-D, 3-D or 2-D-array texture (glTextureStorage*), move-only.
// New textures sample with CLAMP_TO_EDGE and LINEAR filtering (NEAREST for integer formats,
// which are incomplete with LINEAR) so a single-level texture is complete from the start; GL's
// default min filter needs mipmaps.
class Texture {
public:
    Texture() = default;
    static Texture create2D(GLenum internalFormat, int width, int height, int levels = 1);
    static Texture create3D(GLenum internalFormat, int width, int height, int depth, int levels = 1);
    static Texture create2DArray(GLenum internalFormat, int width, int height, int layers, int levels = 1);

    Texture(Texture&& other) noexcept;
    Texture& operator=(Texture&& other) noexcept;
    Texture(const Texture&) = delete;
    Texture& operator=(const Texture&) = delete;
    ~Texture();

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    GLenum target() const { return target_; }
    GLenum internalFormat() const { return internalFormat_; }
    int width(int level = 0) const;
    int height(int level = 0) const;
    int depth(int level = 0) const; // layers for 2-D arrays (not halved per level), 1 for 2-D
    int levels() const { return levels_; }
    std::size_t texelCount(int level = 0) const;
    std::int64_t storageBytes() const { return bytes_; } // every level, as counted in GpuBytes.h

    // Any client format/type (GL_RED_INTEGER, GL_HALF_FLOAT, packed types …). Rows are tightly
    // packed (alignment 1). For download, `bytes` is the size of `data`; the driver checks it.
    void upload(GLenum format, GLenum type, const void* data, int level = 0);
    void uploadRegion(int x, int y, int z, int w, int h, int d, GLenum format, GLenum type, const void* data,
                      int level = 0);
    void download(GLenum format, GLenum type, void* data, std::size_t bytes, int level = 0) const;

    // Typed: the client format follows the internal format's channel count (and integer-ness), the
    // type follows T; data.size() must be texelCount(level) × channels.
    template <TexelComponent T> void upload(std::span<const T> data, int level = 0) {
        checkComponentCount(data.size(), level);
        upload(clientFormat(), clientType<T>(), data.data(), level);
    }
    template <TexelComponent T> void upload(const std::vector<T>& data, int level = 0) {
        upload(std::span<const T>(data), level);
    }
    template <TexelComponent T> std::vector<T> download(int level = 0) const {
        std::vector<T> out(texelCount(level) * static_cast<std::size_t>(textureFormatInfo(internalFormat_).channels));
        download(clientFormat(), clientType<T>(), out.data(), out.size() * sizeof(T), level);
        return out;
    }

    void setFilter(GLenum minFilter, GLenum magFilter);
    void setWrap(GLenum wrap);
    void setWrap(GLenum s, GLenum t, GLenum r);
    void generateMipmaps();

    void bind(GLuint unit) const;
    // Binds all layers/slices (layered for 3-D and array textures) for imageLoad/imageStore.
    void bindImage(GLuint unit, GLenum access, int level = 0) const;

private:
    static Texture create(GLenum target, GLenum internalFormat, int w, int h, int d, int levels);
    GLenum clientFormat() const;
    template <class T> static constexpr GLenum clientType() {
        if constexpr (std::is_same_v<T, float>) return GL_FLOAT;
        else if constexpr (std::is_same_v<T, std::uint8_t>) return GL_UNSIGNED_BYTE;
        else if constexpr (std::is_same_v<T, std::int8_t>) return GL_BYTE;
        else if constexpr (std::is_same_v<T, std::uint16_t>) return GL_UNSIGNED_SHORT;
        else if constexpr (std::is_same_v<T, std::int16_t>) return GL_SHORT;
        else if constexpr (std::is_same_v<T, std::uint32_t>) return GL_UNSIGNED_INT;
        else return GL_INT;
    }
    void checkComponentCount(std::size_t count, int level) const;

    GLuint id_ = 0;
    GLenum target_ = 0;
    GLenum internalFormat_ = 0;
    int width_ = 0, height_ = 0, depth_ = 0, levels_ = 0;
    std::int64_t bytes_ = 0; // the storage of every level (GpuBytes.h)
};

} // namespace mvr::gl
