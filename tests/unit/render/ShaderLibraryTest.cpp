// ShaderLibrary include expansion; no GL needed.
#include "render/ShaderLibrary.h"
#include "render/gl/GlError.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace mvr {
namespace {

using Files = std::map<std::string, std::string, std::less<>>;

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
    return n;
}

std::string errorOf(const ShaderLibrary& lib, std::string_view name) {
    try {
        (void)lib.expand(name);
    } catch (const gl::GlError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ShaderLibrary, VersionFirstThenDefinesThenLineDirective) {
    const ShaderLibrary lib(Files{{"main.frag", "void main() {}\n"}});
    const std::string text = lib.expand("main.frag", "#define A 1\n#define B 2");
    EXPECT_EQ(text, "#version 450 core\n#define A 1\n#define B 2\n#line 1 0\nvoid main() {}\n");
}

TEST(ShaderLibrary, NestedIncludesWithLineDirectives) {
    const ShaderLibrary lib(Files{
        {"modes/a.frag", "// a\n#include \"../common/b.glsl\"\nfloat a;\n"},
        {"common/b.glsl", "#include \"c.glsl\"\nfloat b;\n"},  // relative to common/
        {"common/c.glsl", "float c;\n"},
    });
    const ExpandedShader e = lib.expandWithLegend("modes/a.frag");
    EXPECT_EQ(e.files, (std::vector<std::string>{"modes/a.frag", "common/b.glsl", "common/c.glsl"}));
    EXPECT_EQ(e.text, "#version 450 core\n"
                      "#line 1 0\n// a\n"
                      "#line 100001 1\n"       // file k > 0: lines k * 100000 + n
                      "#line 200001 2\nfloat c;\n"
                      "#line 100002 1\nfloat b;\n"
                      "#line 3 0\nfloat a;\n");
}

TEST(ShaderLibrary, IncludeResolvesFromRootToo) {
    const ShaderLibrary lib(Files{{"modes/a.frag", "#include \"common/b.glsl\"\n"}, {"common/b.glsl", "float b;\n"}});
    EXPECT_NE(lib.expand("modes/a.frag").find("float b;"), std::string::npos);
}

TEST(ShaderLibrary, IncludeOnce) {
    const ShaderLibrary lib(Files{
        {"main.comp", "#include \"x.glsl\"\n#include \"y.glsl\"\n#include \"x.glsl\"\n"},
        {"x.glsl", "float x;\n"},
        {"y.glsl", "#include \"x.glsl\"\nfloat y;\n"},
    });
    const std::string text = lib.expand("main.comp");
    EXPECT_EQ(count(text, "float x;"), 1u);
    EXPECT_EQ(count(text, "float y;"), 1u);
}

TEST(ShaderLibrary, CycleIsAnErrorWithTheChain) {
    const ShaderLibrary lib(Files{
        {"a.glsl", "#include \"b.glsl\"\n"},
        {"b.glsl", "\n#include \"a.glsl\"\n"},
    });
    const std::string message = errorOf(lib, "a.glsl");
    EXPECT_NE(message.find("cycle"), std::string::npos) << message;
    EXPECT_NE(message.find("a.glsl -> b.glsl -> a.glsl"), std::string::npos) << message;
    EXPECT_NE(message.find("b.glsl:2"), std::string::npos) << message;
}

TEST(ShaderLibrary, MissingIncludeNamesFileAndIncluder) {
    const ShaderLibrary lib(Files{{"modes/a.frag", "\n\n#include \"nope.glsl\"\n"}});
    const std::string message = errorOf(lib, "modes/a.frag");
    EXPECT_NE(message.find("nope.glsl"), std::string::npos) << message;
    EXPECT_NE(message.find("modes/a.frag:3"), std::string::npos) << message;
}

TEST(ShaderLibrary, MissingShaderThrowsWithName) {
    const ShaderLibrary lib(Files{{"x.glsl", ""}});
    try {
        (void)lib.source("missing/shader.frag");
        FAIL() << "no exception";
    } catch (const gl::GlError& e) {
        EXPECT_NE(std::string(e.what()).find("missing/shader.frag"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("x.glsl"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)lib.expand("missing.frag"), gl::GlError);
}

TEST(ShaderLibrary, VersionInsideFilesIsBlankedKeepingLineNumbers) {
    const ShaderLibrary lib(Files{{"main.comp", "#version 430\nvoid main() {}\n"}});
    const std::string text = lib.expand("main.comp");
    EXPECT_EQ(text.rfind("#version 450 core\n", 0), 0u);
    EXPECT_NE(text.find("#line 1 0\n// (#version set by ShaderLibrary)\nvoid main() {}\n"), std::string::npos) << text;
}

TEST(ShaderLibraryEmbedded, ContainsTheTestShaders) {
    const ShaderLibrary& lib = ShaderLibrary::embedded();
    EXPECT_TRUE(lib.contains("test/fill.comp"));
    EXPECT_TRUE(lib.contains("test/include_me.glsl"));
    const ExpandedShader e = lib.expandWithLegend("test/fill.comp");
    EXPECT_EQ(e.files, (std::vector<std::string>{"test/fill.comp", "test/include_me.glsl"}));
    EXPECT_NE(e.text.find("uint fillValue(uint index)"), std::string::npos);
    EXPECT_EQ(count(e.text, "#include"), 0u);
}

} // namespace
} // namespace mvr
