#pragma once
// The compiled GL programs of one renderer, by shader and defines: the fragment passes' full-screen
// programs and the full-data modes' compute programs are compiled once and kept in the renderer's
// derived-resource cache (DerivedTables), released with it.
#include "render/gl/Program.h"

#include <map>
#include <string>

namespace mvr {

class ShaderLibrary;

class ProgramCache {
public:
    // common/fullscreen.vert + `fragment` of `lib`.
    const gl::Program& graphics(const std::string& fragment, const ShaderLibrary& lib);
    // The compute shader `shader` of the embedded library, compiled with `defines`.
    const gl::Program& compute(const std::string& shader, const std::string& defines = {});
    void clear() { programs_.clear(); }
    // Programs compiled so far (tests: a mode switch back compiles nothing).
    int builds() const { return builds_; }

private:
    std::map<std::string, gl::Program> programs_;
    int builds_ = 0;
};

} // namespace mvr
