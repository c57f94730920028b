#include "render/gl/Program.h"

#include "render/gl/GlError.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <map>
#include <regex>
#include <sstream>
#include <utility>

namespace mvr::gl {
namespace {

std::string infoLog(GLuint object, bool isShader) {
    GLint length = 0;
    if (isShader) glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    else glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    if (length <= 1) return "(the driver gave no info log)";
    std::string log(static_cast<std::size_t>(length), '\0');
    GLsizei written = 0;
    if (isShader) glGetShaderInfoLog(object, length, &written, log.data());
    else glGetProgramInfoLog(object, length, &written, log.data());
    log.resize(static_cast<std::size_t>(written));
    while (!log.empty() && (log.back() == '\n' || log.back() == '\0')) log.pop_back();
    return log;
}

// Maps (source-string number, line) to the text of that line by replaying the #line directives
// in the source, exactly as the compiler numbers lines (GLSL ≥ 3.30: after `#line L S` the next
// line is line L of string S).
std::map<std::pair<int, int>, std::string> lineTable(const std::string& source) {
    static const std::regex lineDirective(R"(^\s*#\s*line\s+(\d+)(?:\s+(\d+))?)");
    std::map<std::pair<int, int>, std::string> table;
    std::istringstream in(source);
    std::string text;
    int line = 1;
    int string = 0;
    while (std::getline(in, text)) {
        std::smatch m;
        if (std::regex_search(text, m, lineDirective)) {
            line = std::stoi(m[1].str());
            if (m[2].matched) string = std::stoi(m[2].str());
            continue;
        }
        table.emplace(std::make_pair(string, line), text);
        ++line;
    }
    return table;
}

std::string describeCompileError(const std::string& program, const ShaderStage& stage, const std::string& log) {
    std::ostringstream msg;
    msg << "failed to compile the " << shaderStageName(stage.type) << " shader of program \"" << program
        << "\":\n" << log << '\n';
    const auto nameOf = [&](int s) -> std::string {
        if (s >= 0 && static_cast<std::size_t>(s) < stage.sourceNames.size()) return stage.sourceNames[static_cast<std::size_t>(s)];
        return s == 0 && stage.sourceNames.empty() ? program : "string " + std::to_string(s);
    };
    if (!stage.sourceNames.empty()) {
        msg << "source strings:";
        for (std::size_t i = 0; i < stage.sourceNames.size(); ++i) msg << (i ? ", " : " ") << i << " = " << stage.sourceNames[i];
        msg << " (line numbers of string S > 0 are S*" << kSourceLineStride << " + line)\n";
    }
    // Log references: Mesa "0:12(3): error", NVIDIA "0(12) : error", AMD/Intel "ERROR: 0:12: ".
    static const std::regex reference(R"((?:^|\s)(\d+)[:(](\d+)[):(])");
    const auto table = lineTable(stage.source);
    std::istringstream in(log);
    std::string logLine;
    std::vector<std::pair<int, int>> seen;
    std::ostringstream lines;
    while (std::getline(in, logLine)) {
        std::smatch m;
        if (!std::regex_search(logLine, m, reference)) continue;
        int string = std::stoi(m[1].str());
        const int line = std::stoi(m[2].str());
        if (line >= kSourceLineStride) string = line / kSourceLineStride; // the log's number may be a lost 0
        auto it = table.find({string, line});
        if (it == table.end()) {
            // Hand-written #line directives: accept a line number that only one string has.
            int matches = 0;
            for (auto t = table.begin(); t != table.end(); ++t)
                if (t->first.second == line && ++matches == 1) it = t;
            if (matches != 1) it = table.end();
            else string = it->first.first;
        }
        const std::pair<int, int> key{string, line};
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
        seen.push_back(key);
        lines << "  " << nameOf(string) << ':' << (line % kSourceLineStride) << ": "
              << (it != table.end() ? it->second : std::string("?")) << '\n';
    }
    if (!seen.empty()) msg << "at:\n" << lines.str();
    std::string s = msg.str();
    if (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
}

GLuint compileStage(const std::string& program, const ShaderStage& stage) {
    const GLuint shader = glCreateShader(stage.type);
    if (shader == 0)
        throw GlError("program \"" + program + "\": cannot create a " + shaderStageName(stage.type) + " shader");
    const char* text = stage.source.c_str();
    const auto length = static_cast<GLint>(stage.source.size());
    glShaderSource(shader, 1, &text, &length);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = infoLog(shader, true);
        glDeleteShader(shader);
        throw GlError(describeCompileError(program, stage, log));
    }
    return shader;
}

} // namespace

const char* shaderStageName(GLenum type) {
    switch (type) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_FRAGMENT_SHADER: return "fragment";
    case GL_COMPUTE_SHADER: return "compute";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_TESS_CONTROL_SHADER: return "tessellation-control";
    case GL_TESS_EVALUATION_SHADER: return "tessellation-evaluation";
    default: return "unknown-stage";
    }
}

Program::Program(std::string name, const std::vector<ShaderStage>& stages) : name_(std::move(name)) {
    if (stages.empty()) throw GlError("program \"" + name_ + "\" has no shader stages");
    std::vector<GLuint> shaders;
    const auto cleanup = [&] {
        for (GLuint s : shaders) glDeleteShader(s);
    };
    try {
        for (const ShaderStage& stage : stages) shaders.push_back(compileStage(name_, stage));
    } catch (...) {
        cleanup();
        throw;
    }
    id_ = glCreateProgram();
    for (GLuint s : shaders) glAttachShader(id_, s);
    glLinkProgram(id_);
    for (GLuint s : shaders) glDetachShader(id_, s);
    cleanup();
    GLint ok = GL_FALSE;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string stagesText;
        for (const ShaderStage& stage : stages) stagesText += std::string(stagesText.empty() ? "" : "+") + shaderStageName(stage.type);
        const std::string log = infoLog(id_, false);
        glDeleteProgram(id_);
        id_ = 0;
        throw GlError("failed to link program \"" + name_ + "\" (" + stagesText + "):\n" + log);
    }
}

Program Program::compute(std::string name, ShaderStage stage) {
    stage.type = GL_COMPUTE_SHADER;
    return Program(std::move(name), {std::move(stage)});
}

Program Program::graphics(std::string name, ShaderStage vertex, ShaderStage fragment) {
    vertex.type = GL_VERTEX_SHADER;
    fragment.type = GL_FRAGMENT_SHADER;
    return Program(std::move(name), {std::move(vertex), std::move(fragment)});
}

Program::Program(Program&& o) noexcept
    : id_(std::exchange(o.id_, 0)), name_(std::move(o.name_)), locations_(std::move(o.locations_)) {}

Program& Program::operator=(Program&& o) noexcept {
    if (this != &o) {
        if (id_ != 0) glDeleteProgram(id_);
        id_ = std::exchange(o.id_, 0);
        name_ = std::move(o.name_);
        locations_ = std::move(o.locations_);
    }
    return *this;
}

Program::~Program() {
    if (id_ != 0) glDeleteProgram(id_);
}

void Program::use() const { glUseProgram(id_); }

GLint Program::uniformLocation(std::string_view uniform) const {
    if (const auto it = locations_.find(uniform); it != locations_.end()) return it->second;
    const std::string key(uniform);
    const GLint location = id_ != 0 ? glGetUniformLocation(id_, key.c_str()) : -1;
    locations_.emplace(key, location);
    return location;
}

void Program::setUniform(std::string_view u, int v) const { glProgramUniform1i(id_, uniformLocation(u), v); }
void Program::setUniform(std::string_view u, unsigned v) const { glProgramUniform1ui(id_, uniformLocation(u), v); }
void Program::setUniform(std::string_view u, float v) const { glProgramUniform1f(id_, uniformLocation(u), v); }
void Program::setUniform(std::string_view u, bool v) const { glProgramUniform1i(id_, uniformLocation(u), v ? 1 : 0); }
void Program::setUniform(std::string_view u, const glm::vec2& v) const {
    glProgramUniform2fv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::vec3& v) const {
    glProgramUniform3fv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::vec4& v) const {
    glProgramUniform4fv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::ivec2& v) const {
    glProgramUniform2iv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::ivec3& v) const {
    glProgramUniform3iv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::ivec4& v) const {
    glProgramUniform4iv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::uvec2& v) const {
    glProgramUniform2uiv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::uvec3& v) const {
    glProgramUniform3uiv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::uvec4& v) const {
    glProgramUniform4uiv(id_, uniformLocation(u), 1, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::mat3& v) const {
    glProgramUniformMatrix3fv(id_, uniformLocation(u), 1, GL_FALSE, glm::value_ptr(v));
}
void Program::setUniform(std::string_view u, const glm::mat4& v) const {
    glProgramUniformMatrix4fv(id_, uniformLocation(u), 1, GL_FALSE, glm::value_ptr(v));
}

} // namespace mvr::gl
