#include "render/gl/Texture.h"

#include "render/gl/GlError.h"
#include "render/gl/GpuBytes.h"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

namespace mvr::gl {
namespace {

// Pixel-store alignment is global state; transfers use 1 (tight rows, any width) and put the
// previous value back so code outside the wrappers is not surprised.
class ScopedAlignment {
public:
    explicit ScopedAlignment(GLenum which) : which_(which) {
        glGetIntegerv(which_, &previous_);
        if (previous_ != 1) glPixelStorei(which_, 1);
    }
    ~ScopedAlignment() {
        if (previous_ != 1) glPixelStorei(which_, previous_);
    }
    ScopedAlignment(const ScopedAlignment&) = delete;
    ScopedAlignment& operator=(const ScopedAlignment&) = delete;

private:
    GLenum which_;
    GLint previous_ = 4;
};

std::string hex(GLenum v) {
    static constexpr char digits[] = "0123456789abcdef";
    std::string s = "0x";
    for (int shift = 12; shift >= 0; shift -= 4) s += digits[(v >> shift) & 0xf];
    return s;
}

const char* targetName(GLenum target) {
    switch (target) {
    case GL_TEXTURE_2D: return "2-D";
    case GL_TEXTURE_3D: return "3-D";
    case GL_TEXTURE_2D_ARRAY: return "2-D array";
    default: return "?";
    }
}

void drainErrors() {
    for (int i = 0; i < 32 && glGetError() != GL_NO_ERROR; ++i) {
    }
}

} // namespace

TextureFormatInfo textureFormatInfo(GLenum f) {
    using K = TextureFormatInfo::Kind;
    switch (f) {
    case GL_R8: case GL_R16: case GL_R8_SNORM: case GL_R16_SNORM: return {1, K::Normalized};
    case GL_RG8: case GL_RG16: case GL_RG8_SNORM: case GL_RG16_SNORM: return {2, K::Normalized};
    case GL_RGB8: case GL_RGB16: case GL_SRGB8: return {3, K::Normalized};
    case GL_RGBA8: case GL_RGBA16: case GL_SRGB8_ALPHA8: case GL_RGB10_A2: case GL_RGBA8_SNORM: return {4, K::Normalized};
    case GL_R16F: case GL_R32F: return {1, K::Float};
    case GL_RG16F: case GL_RG32F: return {2, K::Float};
    case GL_RGB16F: case GL_RGB32F: case GL_R11F_G11F_B10F: return {3, K::Float};
    case GL_RGBA16F: case GL_RGBA32F: return {4, K::Float};
    case GL_R8UI: case GL_R16UI: case GL_R32UI: return {1, K::UnsignedInt};
    case GL_RG8UI: case GL_RG16UI: case GL_RG32UI: return {2, K::UnsignedInt};
    case GL_RGB8UI: case GL_RGB16UI: case GL_RGB32UI: return {3, K::UnsignedInt};
    case GL_RGBA8UI: case GL_RGBA16UI: case GL_RGBA32UI: return {4, K::UnsignedInt};
    case GL_R8I: case GL_R16I: case GL_R32I: return {1, K::SignedInt};
    case GL_RG8I: case GL_RG16I: case GL_RG32I: return {2, K::SignedInt};
    case GL_RGB8I: case GL_RGB16I: case GL_RGB32I: return {3, K::SignedInt};
    case GL_RGBA8I: case GL_RGBA16I: case GL_RGBA32I: return {4, K::SignedInt};
    case GL_DEPTH_COMPONENT16: case GL_DEPTH_COMPONENT24: case GL_DEPTH_COMPONENT32F: return {1, K::Depth};
    default: throw GlError("textureFormatInfo: internal format " + hex(f) + " is not in the table; use the "
                           "upload/download overloads that take an explicit format and type");
    }
}

Texture Texture::create2D(GLenum internalFormat, int width, int height, int levels) {
    return create(GL_TEXTURE_2D, internalFormat, width, height, 1, levels);
}
Texture Texture::create3D(GLenum internalFormat, int width, int height, int depth, int levels) {
    return create(GL_TEXTURE_3D, internalFormat, width, height, depth, levels);
}
Texture Texture::create2DArray(GLenum internalFormat, int width, int height, int layers, int levels) {
    return create(GL_TEXTURE_2D_ARRAY, internalFormat, width, height, layers, levels);
}

Texture Texture::create(GLenum target, GLenum internalFormat, int w, int h, int d, int levels) {
    const std::string what = std::string(targetName(target)) + " texture " + std::to_string(w) + "x" +
                             std::to_string(h) + (target == GL_TEXTURE_2D ? "" : "x" + std::to_string(d)) +
                             " format " + hex(internalFormat);
    if (w <= 0 || h <= 0 || d <= 0 || levels <= 0)
        throw GlError("cannot create " + what + " with " + std::to_string(levels) + " level(s): sizes must be positive");
    Texture t;
    t.target_ = target;
    t.internalFormat_ = internalFormat;
    t.width_ = w;
    t.height_ = h;
    t.depth_ = d;
    t.levels_ = levels;
    drainErrors();
    glCreateTextures(target, 1, &t.id_);
    if (target == GL_TEXTURE_2D) glTextureStorage2D(t.id_, levels, internalFormat, w, h);
    else glTextureStorage3D(t.id_, levels, internalFormat, w, h, d);
    // Allocation is rare and can legitimately fail (size limits, memory): check it here so the
    // failure names the texture instead of surfacing as a black image later.
    if (const GLenum err = glGetError(); err != GL_NO_ERROR)
        throw GlError("cannot create " + what + ": " +
                      (err == GL_OUT_OF_MEMORY ? std::string("out of memory")
                       : err == GL_INVALID_VALUE ? std::string("size beyond the driver's limit (see GlLimits)")
                       : err == GL_INVALID_ENUM ? std::string("not a sized internal format")
                                                : "GL error " + hex(err)));
    bool integer = false;
    try {
        integer = textureFormatInfo(internalFormat).isInteger();
    } catch (const GlError&) {
        // Unlisted formats (compressed, packed) are not integer formats.
    }
    const GLenum mag = integer ? GL_NEAREST : GL_LINEAR;
    const GLenum min = integer ? (levels > 1 ? GL_NEAREST_MIPMAP_NEAREST : GL_NEAREST)
                               : (levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    t.setFilter(min, mag);
    t.setWrap(GL_CLAMP_TO_EDGE);
    for (int level = 0; level < levels; ++level) t.bytes_ += std::int64_t(t.texelCount(level)) * bytesPerTexel(internalFormat);
    countGpuBytes(t.bytes_);
    return t;
}

Texture::Texture(Texture&& o) noexcept
    : id_(std::exchange(o.id_, 0)), target_(o.target_), internalFormat_(o.internalFormat_), width_(o.width_),
      height_(o.height_), depth_(o.depth_), levels_(o.levels_), bytes_(std::exchange(o.bytes_, 0)) {}

Texture& Texture::operator=(Texture&& o) noexcept {
    if (this != &o) {
        if (id_ != 0) glDeleteTextures(1, &id_);
        countGpuBytes(-bytes_);
        bytes_ = std::exchange(o.bytes_, 0);
        id_ = std::exchange(o.id_, 0);
        target_ = o.target_;
        internalFormat_ = o.internalFormat_;
        width_ = o.width_;
        height_ = o.height_;
        depth_ = o.depth_;
        levels_ = o.levels_;
    }
    return *this;
}

Texture::~Texture() {
    if (id_ != 0) glDeleteTextures(1, &id_);
    countGpuBytes(-bytes_);
}

int Texture::width(int level) const { return std::max(1, width_ >> level); }
int Texture::height(int level) const { return std::max(1, height_ >> level); }
int Texture::depth(int level) const {
    return target_ == GL_TEXTURE_3D ? std::max(1, depth_ >> level) : depth_;
}
std::size_t Texture::texelCount(int level) const {
    return static_cast<std::size_t>(width(level)) * static_cast<std::size_t>(height(level)) *
           static_cast<std::size_t>(depth(level));
}

void Texture::upload(GLenum format, GLenum type, const void* data, int level) {
    uploadRegion(0, 0, 0, width(level), height(level), depth(level), format, type, data, level);
}

void Texture::uploadRegion(int x, int y, int z, int w, int h, int d, GLenum format, GLenum type, const void* data,
                           int level) {
    if (id_ == 0) throw GlError("Texture::upload on an empty texture");
    if (level < 0 || level >= levels_ || x < 0 || y < 0 || z < 0 || w < 0 || h < 0 || d < 0 ||
        x + w > width(level) || y + h > height(level) || z + d > depth(level))
        throw GlError("Texture::upload: region (" + std::to_string(x) + "," + std::to_string(y) + "," +
                      std::to_string(z) + ")+(" + std::to_string(w) + "x" + std::to_string(h) + "x" +
                      std::to_string(d) + ") is outside level " + std::to_string(level) + " of a " +
                      std::to_string(width(0)) + "x" + std::to_string(height(0)) + "x" + std::to_string(depth(0)) +
                      " texture");
    ScopedAlignment align(GL_UNPACK_ALIGNMENT);
    if (target_ == GL_TEXTURE_2D) glTextureSubImage2D(id_, level, x, y, w, h, format, type, data);
    else glTextureSubImage3D(id_, level, x, y, z, w, h, d, format, type, data);
}

void Texture::download(GLenum format, GLenum type, void* data, std::size_t bytes, int level) const {
    if (id_ == 0) throw GlError("Texture::download on an empty texture");
    if (level < 0 || level >= levels_) throw GlError("Texture::download: no level " + std::to_string(level));
    if (bytes > std::size_t(std::numeric_limits<GLsizei>::max())) // glGetTextureImage's size is a GLsizei
        throw GlError("Texture::download: " + std::to_string(bytes) + " bytes, more than one read-back can hold (2 GiB)");
    ScopedAlignment align(GL_PACK_ALIGNMENT);
    glGetTextureImage(id_, level, format, type, static_cast<GLsizei>(bytes), data);
}

void Texture::checkComponentCount(std::size_t count, int level) const {
    const auto channels = static_cast<std::size_t>(textureFormatInfo(internalFormat_).channels);
    if (count != texelCount(level) * channels)
        throw GlError("Texture::upload: " + std::to_string(count) + " values given, level " + std::to_string(level) +
                      " needs " + std::to_string(texelCount(level)) + " texels x " + std::to_string(channels) +
                      " channels");
}

GLenum Texture::clientFormat() const {
    const TextureFormatInfo info = textureFormatInfo(internalFormat_);
    if (info.kind == TextureFormatInfo::Kind::Depth) return GL_DEPTH_COMPONENT;
    static constexpr GLenum plain[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
    static constexpr GLenum integer[] = {GL_RED_INTEGER, GL_RG_INTEGER, GL_RGB_INTEGER, GL_RGBA_INTEGER};
    return info.isInteger() ? integer[info.channels - 1] : plain[info.channels - 1];
}

void Texture::setFilter(GLenum minFilter, GLenum magFilter) {
    glTextureParameteri(id_, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(minFilter));
    glTextureParameteri(id_, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(magFilter));
}

void Texture::setWrap(GLenum wrap) { setWrap(wrap, wrap, wrap); }

void Texture::setWrap(GLenum s, GLenum t, GLenum r) {
    glTextureParameteri(id_, GL_TEXTURE_WRAP_S, static_cast<GLint>(s));
    glTextureParameteri(id_, GL_TEXTURE_WRAP_T, static_cast<GLint>(t));
    glTextureParameteri(id_, GL_TEXTURE_WRAP_R, static_cast<GLint>(r));
}

void Texture::generateMipmaps() { glGenerateTextureMipmap(id_); }

void Texture::bind(GLuint unit) const { glBindTextureUnit(unit, id_); }

void Texture::bindImage(GLuint unit, GLenum access, int level) const {
    const GLboolean layered = target_ == GL_TEXTURE_2D ? GL_FALSE : GL_TRUE;
    glBindImageTexture(unit, id_, level, layered, 0, access, internalFormat_);
}

} // namespace mvr::gl
