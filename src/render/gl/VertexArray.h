#pragma once

#include <glad/gl.h>

namespace mvr::gl {

// A vertex array object, move-only. Core profile refuses draws without a bound VAO even when
// the vertex shader makes its positions from gl_VertexID, so full-screen passes bind an empty one.
class VertexArray {
public:
    VertexArray();
    VertexArray(VertexArray&& other) noexcept;
    VertexArray& operator=(VertexArray&& other) noexcept;
    VertexArray(const VertexArray&) = delete;
    VertexArray& operator=(const VertexArray&) = delete;
    ~VertexArray();

    GLuint id() const { return id_; }
    void bind() const;

    // Binds this VAO and draws 3 vertices: the vertex shader is expected to place a triangle
    // covering the viewport from gl_VertexID (e.g. (-1,-1), (3,-1), (-1,3)).
    void drawFullScreenTriangle() const;

private:
    GLuint id_ = 0;
};

} // namespace mvr::gl
