#pragma once

#include <glad/gl.h>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace mvr::gl {

class Texture;

// A framebuffer object with texture attachments, move-only. The renderer always draws into its
// own FBOs (the headless contexts only have a token 16×16 default surface). Attaching a colour
// texture also routes the fragment outputs: draw buffer i ↔ colour attachment i.
class Framebuffer {
public:
    Framebuffer();
    Framebuffer(Framebuffer&& other) noexcept;
    Framebuffer& operator=(Framebuffer&& other) noexcept;
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;
    ~Framebuffer();

    GLuint id() const { return id_; }

    // The texture must outlive its attachment (GL keeps no reference for us).
    void attachColor(GLuint index, const Texture& texture, int level = 0);
    // One layer of a 3-D or array texture.
    void attachColorLayer(GLuint index, const Texture& texture, int layer, int level = 0);
    void attachDepth(const Texture& texture, int level = 0);

    // Throws GlError naming `what` (for the message) and the status if the FBO is not complete.
    void checkComplete(std::string_view what = "framebuffer") const;

    // Binds as GL_FRAMEBUFFER (draw and read).
    void bind() const;
    static void bindDefault();

    // glReadnPixels from colour attachment `index`; `bytes` is the size of `data`. The read
    // binding is restored afterwards.
    void readPixels(GLuint index, int x, int y, int width, int height, GLenum format, GLenum type, void* data,
                    std::size_t bytes) const;
    // RGBA float read-back of a region (works for any colour format).
    std::vector<float> readPixelsRgba32f(GLuint index, int x, int y, int width, int height) const;

private:
    void updateDrawBuffers();

    GLuint id_ = 0;
    std::uint32_t colorMask_ = 0; // bit i: colour attachment i is attached
};

} // namespace mvr::gl
