#include "render/ShaderLibrary.h"

#include "render/gl/GlError.h"

#include <algorithm>
#include <set>
#include <sstream>

namespace mvr {
namespace {

// "a/b/../c/./d.glsl" → "a/c/d.glsl"; returns "" for paths that climb above the root.
std::string normalise(std::string_view path) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (start <= path.size()) {
        std::size_t end = path.find('/', start);
        if (end == std::string_view::npos) end = path.size();
        const std::string_view part = path.substr(start, end - start);
        if (part == "..") {
            if (parts.empty()) return {};
            parts.pop_back();
        } else if (!part.empty() && part != ".") {
            parts.emplace_back(part);
        }
        start = end + 1;
    }
    std::string out;
    for (const auto& p : parts) out += (out.empty() ? "" : "/") + p;
    return out;
}

std::string folderOf(std::string_view path) {
    const std::size_t slash = path.rfind('/');
    return slash == std::string_view::npos ? std::string() : std::string(path.substr(0, slash + 1));
}

std::string_view trimLeft(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    return s;
}

// Recognises a preprocessor line `# <keyword> …` and returns what follows the keyword.
bool directive(std::string_view line, std::string_view keyword, std::string_view& rest) {
    line = trimLeft(line);
    if (line.empty() || line.front() != '#') return false;
    line = trimLeft(line.substr(1));
    if (line.substr(0, keyword.size()) != keyword) return false;
    line.remove_prefix(keyword.size());
    if (!line.empty() && line.front() != ' ' && line.front() != '\t' && line.front() != '"' && line.front() != '<')
        return false;
    rest = trimLeft(line);
    return true;
}

std::string chain(const std::vector<std::string>& stack, std::string_view last) {
    std::string s;
    for (const auto& f : stack) s += f + " -> ";
    return s + std::string(last);
}

class Expander {
public:
    Expander(const ShaderLibrary& library, ExpandedShader& out) : library_(library), out_(out) {}

    void file(const std::string& name) {
        const int index = static_cast<int>(out_.files.size());
        out_.files.push_back(name);
        included_.insert(name);
        stack_.push_back(name);
        const std::string_view text = library_.source(name);
        const int base = index * gl::kSourceLineStride; // see gl::kSourceLineStride
        out_.text += "#line " + std::to_string(base + 1) + " " + std::to_string(index) + "\n";
        int lineNo = 0;
        std::size_t start = 0;
        while (start < text.size()) {
            std::size_t end = text.find('\n', start);
            if (end == std::string_view::npos) end = text.size();
            const std::string_view line = text.substr(start, end - start);
            start = end + 1;
            if (++lineNo >= gl::kSourceLineStride)
                throw gl::GlError(name + " has more than " + std::to_string(gl::kSourceLineStride - 1) + " lines");
            std::string_view rest;
            if (directive(line, "include", rest)) {
                include(name, lineNo, rest);
                // Back in this file: the next line is lineNo + 1.
                out_.text += "#line " + std::to_string(base + lineNo + 1) + " " + std::to_string(index) + "\n";
            } else if (directive(line, "version", rest)) {
                out_.text += "// (#version set by ShaderLibrary)\n";
            } else {
                out_.text.append(line);
                out_.text += '\n';
            }
        }
        stack_.pop_back();
    }

private:
    void include(const std::string& from, int lineNo, std::string_view rest) {
        const std::string where = from + ":" + std::to_string(lineNo);
        if (rest.size() < 2 || rest.front() != '"')
            throw gl::GlError(where + ": malformed #include (expected #include \"relative/path.glsl\")");
        const std::size_t close = rest.find('"', 1);
        if (close == std::string_view::npos) throw gl::GlError(where + ": #include without closing quote");
        const std::string_view target = rest.substr(1, close - 1);
        std::string resolved = normalise(folderOf(from) + std::string(target));
        if (resolved.empty() || !library_.contains(resolved)) {
            const std::string fromRoot = normalise(target);
            if (!fromRoot.empty() && library_.contains(fromRoot)) {
                resolved = fromRoot;
            } else {
                throw gl::GlError(where + ": included shader \"" + std::string(target) + "\" not found (looked for \"" +
                                  normalise(folderOf(from) + std::string(target)) + "\" and \"" + fromRoot +
                                  "\"; include chain " + chain(stack_, target) + ")");
            }
        }
        if (std::find(stack_.begin(), stack_.end(), resolved) != stack_.end())
            throw gl::GlError(where + ": #include cycle: " + chain(stack_, resolved));
        if (included_.count(resolved) != 0) return; // include-once
        file(resolved);
    }

    const ShaderLibrary& library_;
    ExpandedShader& out_;
    std::vector<std::string> stack_;
    std::set<std::string, std::less<>> included_;
};

} // namespace

ShaderLibrary::ShaderLibrary() {
    for (const EmbeddedShader& s : embeddedShaders()) files_.emplace(std::string(s.path), std::string(s.source));
}

ShaderLibrary::ShaderLibrary(std::map<std::string, std::string, std::less<>> files) : files_(std::move(files)) {}

const ShaderLibrary& ShaderLibrary::embedded() {
    static const ShaderLibrary library;
    return library;
}

bool ShaderLibrary::contains(std::string_view name) const { return files_.find(name) != files_.end(); }

std::string_view ShaderLibrary::source(std::string_view name) const {
    if (const auto it = files_.find(name); it != files_.end()) return it->second;
    // List the files of the same folder (or all, if few) to make typos obvious.
    const std::string folder = folderOf(name);
    std::string known;
    int listed = 0;
    for (const auto& [path, text] : files_) {
        if (!folder.empty() && path.rfind(folder, 0) != 0 && files_.size() > 20) continue;
        if (++listed > 30) {
            known += ", …";
            break;
        }
        known += (known.empty() ? "" : ", ") + path;
    }
    throw gl::GlError("shader \"" + std::string(name) + "\" is not in the shader library (" +
                      (known.empty() ? std::string("it is empty") : "known: " + known) + ")");
}

std::vector<std::string> ShaderLibrary::names() const {
    std::vector<std::string> out;
    out.reserve(files_.size());
    for (const auto& [path, text] : files_) out.push_back(path);
    return out;
}

ExpandedShader ShaderLibrary::expandWithLegend(std::string_view name, std::string_view defines) const {
    ExpandedShader out;
    out.text = "#version 450 core\n";
    out.text.append(defines);
    if (!defines.empty() && defines.back() != '\n') out.text += '\n';
    const std::string root = normalise(name);
    (void)source(root.empty() ? std::string(name) : root); // throws for an unknown shader
    Expander(*this, out).file(root);
    return out;
}

std::string ShaderLibrary::expand(std::string_view name, std::string_view defines) const {
    return expandWithLegend(name, defines).text;
}

gl::ShaderStage ShaderLibrary::stage(GLenum type, std::string_view name, std::string_view defines) const {
    ExpandedShader e = expandWithLegend(name, defines);
    return gl::ShaderStage{type, std::move(e.text), std::move(e.files)};
}

} // namespace mvr
