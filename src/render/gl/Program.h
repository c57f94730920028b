#pragma once

#include <glad/gl.h>
#include <glm/glm.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace mvr::gl {

// Lines of source string S > 0 are numbered S × kSourceLineStride + line (`#line 100007 1` is
// line 7 of file 1). Mesa reports semantic errors with source-string number 0 whatever `#line`
// said (only syntax errors keep it), so the file must be recoverable from the line number alone.
inline constexpr int kSourceLineStride = 100000;

// One stage's GLSL. `sourceNames` is the legend for `#line L S` directives in `source`: file
// S is sourceNames[S] (ShaderLibrary::stage fills both, numbering lines as above); empty means
// the whole source is the program's own name.
struct ShaderStage {
    GLenum type = GL_COMPUTE_SHADER; // GL_VERTEX_SHADER, GL_FRAGMENT_SHADER, GL_COMPUTE_SHADER, …
    std::string source;
    std::vector<std::string> sourceNames;
};

// "vertex", "fragment", "compute", … for messages.
const char* shaderStageName(GLenum type);

// A linked program, move-only. Compile and link failures throw GlError with the program's name,
// the stage, the driver's info log, the legend of source-string numbers and, for each line the
// log refers to, "file:line: text" — so an error in an included file names that file.
class Program {
public:
    Program() = default;
    Program(std::string name, const std::vector<ShaderStage>& stages);
    static Program compute(std::string name, ShaderStage stage);
    static Program graphics(std::string name, ShaderStage vertex, ShaderStage fragment);

    Program(Program&& other) noexcept;
    Program& operator=(Program&& other) noexcept;
    Program(const Program&) = delete;
    Program& operator=(const Program&) = delete;
    ~Program();

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    const std::string& name() const { return name_; }
    void use() const;

    // Cached per name; -1 for a uniform the linker removed (GL ignores sets to -1, and so do the
    // setters: a uniform unused in one #define variant is not an error).
    GLint uniformLocation(std::string_view uniform) const;
    bool hasUniform(std::string_view uniform) const { return uniformLocation(uniform) >= 0; }

    // glProgramUniform*: no need to use() the program first.
    void setUniform(std::string_view uniform, int v) const;
    void setUniform(std::string_view uniform, unsigned v) const;
    void setUniform(std::string_view uniform, float v) const;
    void setUniform(std::string_view uniform, bool v) const;
    void setUniform(std::string_view uniform, const glm::vec2& v) const;
    void setUniform(std::string_view uniform, const glm::vec3& v) const;
    void setUniform(std::string_view uniform, const glm::vec4& v) const;
    void setUniform(std::string_view uniform, const glm::ivec2& v) const;
    void setUniform(std::string_view uniform, const glm::ivec3& v) const;
    void setUniform(std::string_view uniform, const glm::ivec4& v) const;
    void setUniform(std::string_view uniform, const glm::uvec2& v) const;
    void setUniform(std::string_view uniform, const glm::uvec3& v) const;
    void setUniform(std::string_view uniform, const glm::uvec4& v) const;
    void setUniform(std::string_view uniform, const glm::mat3& v) const;
    void setUniform(std::string_view uniform, const glm::mat4& v) const;

private:
    struct StringHash {
        using is_transparent = void;
        std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
    };

    GLuint id_ = 0;
    std::string name_;
    mutable std::unordered_map<std::string, GLint, StringHash, std::equal_to<>> locations_;
};

} // namespace mvr::gl
