#include "render/ProgramCache.h"

#include "render/ShaderLibrary.h"

namespace mvr {

const gl::Program& ProgramCache::graphics(const std::string& fragment, const ShaderLibrary& lib) {
    auto it = programs_.find(fragment);
    if (it != programs_.end()) return it->second;
    gl::Program p = gl::Program::graphics(fragment, lib.stage(GL_VERTEX_SHADER, "common/fullscreen.vert"),
                                          lib.stage(GL_FRAGMENT_SHADER, fragment));
    ++builds_;
    return programs_.emplace(fragment, std::move(p)).first->second;
}

const gl::Program& ProgramCache::compute(const std::string& shader, const std::string& defines) {
    const std::string key = shader + "|" + defines;
    auto it = programs_.find(key);
    if (it != programs_.end()) return it->second;
    gl::Program p = gl::Program::compute(shader, ShaderLibrary::embedded().stage(GL_COMPUTE_SHADER, shader, defines));
    ++builds_;
    return programs_.emplace(key, std::move(p)).first->second;
}

} // namespace mvr
