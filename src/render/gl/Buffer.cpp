#include "render/gl/Buffer.h"

#include "render/gl/GlError.h"
#include "render/gl/GpuBytes.h"

#include <string>
#include <utility>

namespace mvr::gl {

Buffer::Buffer(std::size_t bytes, const void* data, GLbitfield flags) : size_(bytes), flags_(flags) {
    if (bytes == 0) throw GlError("Buffer: cannot create a buffer of 0 bytes");
    for (int i = 0; i < 32 && glGetError() != GL_NO_ERROR; ++i) {
    }
    glCreateBuffers(1, &id_);
    glNamedBufferStorage(id_, static_cast<GLsizeiptr>(bytes), data, flags);
    // Large allocations can fail for real (out of memory): say so now, with the size.
    if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
        glDeleteBuffers(1, &id_);
        id_ = 0;
        throw GlError("Buffer: cannot allocate " + std::to_string(bytes) + " bytes" +
                      (err == GL_OUT_OF_MEMORY ? std::string(": out of memory")
                                               : ": GL error " + std::to_string(err)));
    }
    countGpuBytes(std::int64_t(bytes));
}

Buffer::Buffer(Buffer&& o) noexcept
    : id_(std::exchange(o.id_, 0)), size_(std::exchange(o.size_, 0)), flags_(std::exchange(o.flags_, 0)) {}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
    if (this != &o) {
        if (id_ != 0) {
            glDeleteBuffers(1, &id_);
            countGpuBytes(-std::int64_t(size_));
        }
        id_ = std::exchange(o.id_, 0);
        size_ = std::exchange(o.size_, 0);
        flags_ = std::exchange(o.flags_, 0);
    }
    return *this;
}

Buffer::~Buffer() {
    if (id_ != 0) {
        glDeleteBuffers(1, &id_);
        countGpuBytes(-std::int64_t(size_));
    }
}

void Buffer::checkRange(const char* what, std::size_t offset, std::size_t bytes) const {
    if (id_ == 0) throw GlError(std::string("Buffer::") + what + " on an empty buffer");
    if (offset > size_ || bytes > size_ - offset)
        throw GlError(std::string("Buffer::") + what + ": range [" + std::to_string(offset) + ", " +
                      std::to_string(offset + bytes) + ") is outside the buffer of " + std::to_string(size_) +
                      " bytes");
}

void Buffer::upload(std::size_t offset, std::size_t bytes, const void* data) {
    checkRange("upload", offset, bytes);
    if ((flags_ & GL_DYNAMIC_STORAGE_BIT) == 0)
        throw GlError("Buffer::upload: the buffer was created without GL_DYNAMIC_STORAGE_BIT");
    if (bytes == 0) return;
    glNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void Buffer::clear() {
    if (id_ == 0) throw GlError("Buffer::clear on an empty buffer");
    glClearNamedBufferData(id_, GL_R8UI, GL_RED_INTEGER, GL_UNSIGNED_BYTE, nullptr);
}

void Buffer::download(std::size_t offset, std::size_t bytes, void* data) const {
    checkRange("download", offset, bytes);
    if (bytes == 0) return;
    glGetNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

void* Buffer::map(std::size_t offset, std::size_t bytes, GLbitfield access) {
    checkRange("map", offset, bytes);
    void* p = glMapNamedBufferRange(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), access);
    if (p == nullptr)
        throw GlError("Buffer::map failed (access bits must be allowed by the storage flags, and the buffer must "
                      "not be mapped already)");
    return p;
}

void Buffer::unmap() {
    if (id_ != 0) glUnmapNamedBuffer(id_);
}

void Buffer::bind(GLenum target) const { glBindBuffer(target, id_); }

void Buffer::bindBase(GLenum target, GLuint index) const { glBindBufferBase(target, index, id_); }

void Buffer::bindRange(GLenum target, GLuint index, std::size_t offset, std::size_t bytes) const {
    checkRange("bindRange", offset, bytes);
    glBindBufferRange(target, index, id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes));
}

} // namespace mvr::gl
