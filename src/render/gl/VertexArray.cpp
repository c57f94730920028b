#include "render/gl/VertexArray.h"

#include <utility>

namespace mvr::gl {

VertexArray::VertexArray() { glCreateVertexArrays(1, &id_); }

VertexArray::VertexArray(VertexArray&& o) noexcept : id_(std::exchange(o.id_, 0)) {}

VertexArray& VertexArray::operator=(VertexArray&& o) noexcept {
    if (this != &o) {
        if (id_ != 0) glDeleteVertexArrays(1, &id_);
        id_ = std::exchange(o.id_, 0);
    }
    return *this;
}

VertexArray::~VertexArray() {
    if (id_ != 0) glDeleteVertexArrays(1, &id_);
}

void VertexArray::bind() const { glBindVertexArray(id_); }

void VertexArray::drawFullScreenTriangle() const {
    glBindVertexArray(id_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

} // namespace mvr::gl
