#pragma once

#include <stdexcept>
#include <string>

namespace mvr::gl {

// Everything that goes wrong in the GL layer (loading, context creation, shader compilation,
// incomplete framebuffers, allocation failures) is reported as one exception type, so hosts can
// show the message and carry on, or fall back to another backend.
class GlError : public std::runtime_error {
public:
    explicit GlError(const std::string& message) : std::runtime_error(message) {}
};

} // namespace mvr::gl
