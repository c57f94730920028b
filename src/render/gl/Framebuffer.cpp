#include "render/gl/Framebuffer.h"

#include "render/gl/GlError.h"
#include "render/gl/Texture.h"

#include <limits>
#include <string>
#include <utility>

namespace mvr::gl {
namespace {

const char* statusName(GLenum status) {
    switch (status) {
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT (nothing attached)";
    case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
    case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER: return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED (format not colour-renderable?)";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS: return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
    case 0: return "error while checking (invalid framebuffer?)";
    default: return "unknown status";
    }
}

constexpr GLuint kMaxTracked = 32;

} // namespace

Framebuffer::Framebuffer() { glCreateFramebuffers(1, &id_); }

Framebuffer::Framebuffer(Framebuffer&& o) noexcept : id_(std::exchange(o.id_, 0)), colorMask_(std::exchange(o.colorMask_, 0)) {}

Framebuffer& Framebuffer::operator=(Framebuffer&& o) noexcept {
    if (this != &o) {
        if (id_ != 0) glDeleteFramebuffers(1, &id_);
        id_ = std::exchange(o.id_, 0);
        colorMask_ = std::exchange(o.colorMask_, 0);
    }
    return *this;
}

Framebuffer::~Framebuffer() {
    if (id_ != 0) glDeleteFramebuffers(1, &id_);
}

void Framebuffer::attachColor(GLuint index, const Texture& texture, int level) {
    if (index >= kMaxTracked) throw GlError("Framebuffer::attachColor: index " + std::to_string(index) + " too large");
    glNamedFramebufferTexture(id_, GL_COLOR_ATTACHMENT0 + index, texture.id(), level);
    colorMask_ |= 1u << index;
    updateDrawBuffers();
}

void Framebuffer::attachColorLayer(GLuint index, const Texture& texture, int layer, int level) {
    if (index >= kMaxTracked) throw GlError("Framebuffer::attachColorLayer: index " + std::to_string(index) + " too large");
    glNamedFramebufferTextureLayer(id_, GL_COLOR_ATTACHMENT0 + index, texture.id(), level, layer);
    colorMask_ |= 1u << index;
    updateDrawBuffers();
}

void Framebuffer::attachDepth(const Texture& texture, int level) {
    glNamedFramebufferTexture(id_, GL_DEPTH_ATTACHMENT, texture.id(), level);
}

void Framebuffer::updateDrawBuffers() {
    std::vector<GLenum> buffers;
    for (GLuint i = 0; i < kMaxTracked && (colorMask_ >> i) != 0; ++i)
        buffers.push_back((colorMask_ >> i) & 1u ? GL_COLOR_ATTACHMENT0 + i : GL_NONE);
    glNamedFramebufferDrawBuffers(id_, static_cast<GLsizei>(buffers.size()), buffers.data());
}

void Framebuffer::checkComplete(std::string_view what) const {
    const GLenum status = glCheckNamedFramebufferStatus(id_, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw GlError(std::string(what) + " is incomplete: " + statusName(status));
}

void Framebuffer::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, id_); }

void Framebuffer::bindDefault() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

void Framebuffer::readPixels(GLuint index, int x, int y, int width, int height, GLenum format, GLenum type, void* data,
                             std::size_t bytes) const {
    if (index >= kMaxTracked || ((colorMask_ >> index) & 1u) == 0)
        throw GlError("Framebuffer::readPixels: no colour attachment " + std::to_string(index));
    // glReadnPixels takes the buffer size as a GLsizei: above 2 GiB it would wrap negative and GL
    // would read nothing (a black image, no error).
    if (bytes > std::size_t(std::numeric_limits<GLsizei>::max()))
        throw GlError("Framebuffer::readPixels: " + std::to_string(width) + "x" + std::to_string(height) +
                      " needs " + std::to_string(bytes) + " bytes, more than one read-back can hold (2 GiB)");
    GLint previous = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
    GLint alignment = 4;
    glGetIntegerv(GL_PACK_ALIGNMENT, &alignment);
    glNamedFramebufferReadBuffer(id_, GL_COLOR_ATTACHMENT0 + index);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, id_);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadnPixels(x, y, width, height, format, type, static_cast<GLsizei>(bytes), data);
    glPixelStorei(GL_PACK_ALIGNMENT, alignment);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
}

std::vector<float> Framebuffer::readPixelsRgba32f(GLuint index, int x, int y, int width, int height) const {
    if (width < 0 || height < 0) throw GlError("Framebuffer::readPixelsRgba32f: negative size");
    std::vector<float> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    readPixels(index, x, y, width, height, GL_RGBA, GL_FLOAT, out.data(), out.size() * sizeof(float));
    return out;
}

} // namespace mvr::gl
