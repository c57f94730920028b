#pragma once

#include "render/gl/Program.h"

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mvr {

// One file of shaders/, compiled into the binary by cmake/EmbedShaders.cmake.
struct EmbeddedShader {
    std::string_view path;   // relative to shaders/, '/'-separated: "common/ray_setup.glsl"
    std::string_view source;
};

// Every embedded shader (defined in the generated <target>_shaders.cpp).
std::span<const EmbeddedShader> embeddedShaders();

// The result of expanding a shader: the text to compile and the legend of its #line source
// strings (files[S] is the file behind `#line L S`; files[0] is the expanded shader itself).
struct ExpandedShader {
    std::string text;
    std::vector<std::string> files;
};

// GLSL sources by relative path, with `#include "path"` resolved at expansion time.
class ShaderLibrary {
public:
    // The shaders compiled into the binary.
    ShaderLibrary();
    // Sources from memory (tests, tools): path → text.
    explicit ShaderLibrary(std::map<std::string, std::string, std::less<>> files);

    // The library of embedded shaders, built once.
    static const ShaderLibrary& embedded();

    bool contains(std::string_view name) const;
    // Throws gl::GlError naming `name` (and the closest known names) when there is no such file.
    std::string_view source(std::string_view name) const;
    std::vector<std::string> names() const;

    // Resolves #include "x" recursively: first relative to the including file's folder, then to
    // the library root. Each file is inserted once (later includes of it are dropped, as with
    // #pragma once); an include cycle or a missing file throws gl::GlError with the include chain.
    // The text starts with `#version 450 core`, then `defines` (e.g. "#define MODE 2\n"), then
    // the files, each preceded by `#line <n> <file index>` so compiler messages point at the
    // right file and line (lines of file k > 0 are numbered k × gl::kSourceLineStride + n, see
    // there why). #version lines inside files are blanked (the library sets it). Includes are
    // expanded unconditionally: an #include inside an inactive #if block is still inserted.
    std::string expand(std::string_view name, std::string_view defines = {}) const;
    ExpandedShader expandWithLegend(std::string_view name, std::string_view defines = {}) const;

    // Ready for gl::Program: expandWithLegend as a stage of the given type.
    gl::ShaderStage stage(GLenum type, std::string_view name, std::string_view defines = {}) const;

private:
    std::map<std::string, std::string, std::less<>> files_;
};

} // namespace mvr
