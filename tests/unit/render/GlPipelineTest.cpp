// The GL wrappers end to end on both headless backends: shader errors, a fragment pass into a
// float framebuffer, compute into an SSBO, 3-D texture upload and texelFetch.
#include "GlTestContext.h"

#include "render/ShaderLibrary.h"
#include "render/gl/Buffer.h"
#include "render/gl/Framebuffer.h"
#include "render/gl/GlError.h"
#include "render/gl/Program.h"
#include "render/gl/Texture.h"
#include "render/gl/VertexArray.h"

#include <glad/gl.h>

#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

namespace mvr {
namespace {

using test::GlContextTest;

const char* kFullScreenVertex = R"(#version 450 core
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

std::string compileError(const std::string& name, const std::vector<gl::ShaderStage>& stages) {
    try {
        gl::Program program(name, stages);
    } catch (const gl::GlError& e) {
        return e.what();
    }
    return "(no error)";
}

using GlProgramTest = GlContextTest;

TEST_P(GlProgramTest, SyntaxErrorNamesShaderStageAndLine) {
    const std::string source = "#version 450 core\n"    // line 1
                               "out vec4 colour;\n"      // line 2
                               "void main() {\n"         // line 3
                               "    colour = vec4(1.0)\n" // line 4: missing ';'
                               "}\n";                    // line 5: the parser notices here
    const std::string message = compileError("test/broken.frag", {{GL_FRAGMENT_SHADER, source, {}}});
    EXPECT_NE(message.find("test/broken.frag"), std::string::npos) << message;
    EXPECT_NE(message.find("fragment"), std::string::npos) << message;
    // The driver's log (e.g. Mesa "0:5(1): error: syntax error") and our file:line mapping.
    EXPECT_TRUE(message.find("test/broken.frag:4") != std::string::npos ||
                message.find("test/broken.frag:5") != std::string::npos)
        << message;
}

TEST_P(GlProgramTest, ErrorInIncludedFileNamesThatFile) {
    const ShaderLibrary lib(std::map<std::string, std::string, std::less<>>{
        {"modes/m.comp", "layout(local_size_x = 1) in;\n#include \"common/bad.glsl\"\nvoid main() { f(); }\n"},
        {"common/bad.glsl", "// a comment\n\nvoid f() { undeclaredThing = 1; }\n"},
    });
    const std::string message = compileError("modes/m.comp", {lib.stage(GL_COMPUTE_SHADER, "modes/m.comp")});
    EXPECT_NE(message.find("compute"), std::string::npos) << message;
    EXPECT_NE(message.find("1 = common/bad.glsl"), std::string::npos) << message;
    EXPECT_NE(message.find("common/bad.glsl:3: void f() { undeclaredThing = 1; }"), std::string::npos) << message;
}

TEST_P(GlProgramTest, LinkErrorNamesProgram) {
    // The fragment shader reads an input the vertex shader does not write.
    const std::string frag = "#version 450 core\nin vec3 missing;\nout vec4 c;\nvoid main() { c = vec4(missing, 1); }\n";
    const std::string message = compileError(
        "test/unlinked", {{GL_VERTEX_SHADER, kFullScreenVertex, {}}, {GL_FRAGMENT_SHADER, frag, {}}});
    EXPECT_NE(message.find("link"), std::string::npos) << message;
    EXPECT_NE(message.find("test/unlinked"), std::string::npos) << message;
}

TEST_P(GlProgramTest, UniformLocationsAreCachedAndUnusedOnesIgnored) {
    const std::string frag = "#version 450 core\nuniform vec4 tint;\nout vec4 c;\nvoid main() { c = tint; }\n";
    auto program = gl::Program::graphics("test/tint", {GL_VERTEX_SHADER, kFullScreenVertex, {}},
                                         {GL_FRAGMENT_SHADER, frag, {}});
    EXPECT_GE(program.uniformLocation("tint"), 0);
    EXPECT_EQ(program.uniformLocation("tint"), program.uniformLocation(std::string("tint")));
    EXPECT_FALSE(program.hasUniform("notThere"));
    program.setUniform("notThere", 1.0f); // no GL error: location -1 is ignored
    program.setUniform("tint", glm::vec4(1, 2, 3, 4));
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

MVR_INSTANTIATE_FOR_BACKENDS(GlProgramTest);

using GlDrawTest = GlContextTest;

TEST_P(GlDrawTest, FullScreenTriangleIntoRgba32fFramebuffer) {
    const std::string frag = R"(#version 450 core
uniform vec4 colour;
out vec4 result;
void main() { result = colour; }
)";
    auto program = gl::Program::graphics("test/solid", {GL_VERTEX_SHADER, kFullScreenVertex, {}},
                                         {GL_FRAGMENT_SHADER, frag, {}});
    constexpr int W = 17, H = 9; // odd sizes: no reliance on row alignment
    auto target = gl::Texture::create2D(GL_RGBA32F, W, H);
    gl::Framebuffer fb;
    fb.attachColor(0, target);
    fb.checkComplete("test framebuffer");
    fb.bind();
    glViewport(0, 0, W, H);
    const glm::vec4 colour(0.25f, -1.5f, 1e6f, 0.125f); // outside [0,1]: float targets do not clamp
    program.setUniform("colour", colour);
    program.use();
    gl::VertexArray vao;
    vao.drawFullScreenTriangle();
    const std::vector<float> pixels = fb.readPixelsRgba32f(0, 0, 0, W, H);
    ASSERT_EQ(pixels.size(), static_cast<std::size_t>(W * H * 4));
    for (std::size_t i = 0; i < pixels.size(); i += 4) {
        ASSERT_EQ(pixels[i + 0], colour.r) << "pixel " << i / 4;
        ASSERT_EQ(pixels[i + 1], colour.g) << "pixel " << i / 4;
        ASSERT_EQ(pixels[i + 2], colour.b) << "pixel " << i / 4;
        ASSERT_EQ(pixels[i + 3], colour.a) << "pixel " << i / 4;
    }
    gl::Framebuffer::bindDefault();
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(GlDrawTest, ReadBacksAboveTwoGibibytesAreRefusedNotReadAsNothing) {
    // GL's read-back sizes are GLsizei: 3 GiB wrapped negative and gave a black image with only
    // a GL error nobody checked. (The size is what the caller says it will read; nothing is read.)
    auto target = gl::Texture::create2D(GL_RGBA32F, 4, 4);
    gl::Framebuffer fb;
    fb.attachColor(0, target);
    float dummy[64] = {};
    const std::size_t huge = std::size_t(3) << 30;
    EXPECT_THROW(fb.readPixels(0, 0, 0, 4, 4, GL_RGBA, GL_FLOAT, dummy, huge), gl::GlError);
    EXPECT_THROW(target.download(GL_RGBA, GL_FLOAT, dummy, huge), gl::GlError);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    gl::Framebuffer::bindDefault();
}

TEST_P(GlDrawTest, IncompleteFramebufferThrows) {
    gl::Framebuffer empty;
    EXPECT_THROW(empty.checkComplete("empty"), gl::GlError);
}

TEST_P(GlDrawTest, ComputeFromShaderLibraryWritesSsbo) {
    auto program = gl::Program::compute(
        "test/fill.comp", ShaderLibrary::embedded().stage(GL_COMPUTE_SHADER, "test/fill.comp", "#define FILL_OFFSET 100u"));
    constexpr std::uint32_t N = 1000; // not a multiple of the work-group size
    gl::Buffer buffer(N * sizeof(std::uint32_t));
    buffer.clear();
    buffer.bindBase(GL_SHADER_STORAGE_BUFFER, 0);
    program.setUniform("count", N);
    program.use();
    glDispatchCompute((N + 63) / 64, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    const std::vector<std::uint32_t> values = buffer.download<std::uint32_t>();
    ASSERT_EQ(values.size(), N);
    for (std::uint32_t i = 0; i < N; ++i) ASSERT_EQ(values[i], i * 3u + 7u + 100u) << "index " << i;
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(GlDrawTest, BufferUploadMapAndRanges) {
    std::vector<float> data(64);
    std::iota(data.begin(), data.end(), 0.0f);
    auto buffer = gl::Buffer::fromVector(data, GL_DYNAMIC_STORAGE_BIT | GL_MAP_READ_BIT);
    const std::vector<float> part{-1, -2};
    buffer.upload(std::span<const float>(part), 8 * sizeof(float));
    EXPECT_EQ(buffer.download<float>(3, 7 * sizeof(float)), (std::vector<float>{7, -1, -2}));
    const auto* mapped = static_cast<const float*>(buffer.map(0, buffer.size(), GL_MAP_READ_BIT));
    EXPECT_EQ(mapped[63], 63.0f);
    buffer.unmap();
    EXPECT_THROW(buffer.upload(60 * sizeof(float), 8 * sizeof(float), data.data()), gl::GlError);
    EXPECT_THROW(gl::Buffer(0), gl::GlError);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(GlDrawTest, Texture3DR32fTexelFetchIsExact) {
    constexpr int X = 7, Y = 5, Z = 3;
    std::vector<float> voxels(X * Y * Z);
    for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i] = static_cast<float>(i) * 0.1f - 3.3f + 1e-7f * static_cast<float>(i * i);
    auto volume = gl::Texture::create3D(GL_R32F, X, Y, Z);
    volume.upload(voxels);
    EXPECT_EQ(volume.download<float>(), voxels); // read back through GL directly
    const std::string source = R"(#version 450 core
layout(local_size_x = 4, local_size_y = 4, local_size_z = 1) in;
layout(binding = 0) uniform sampler3D volume;
layout(std430, binding = 1) writeonly buffer Out { float values[]; };
void main() {
    ivec3 size = textureSize(volume, 0);
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (any(greaterThanEqual(p, size))) return;
    values[(p.z * size.y + p.y) * size.x + p.x] = texelFetch(volume, p, 0).r;
}
)";
    auto program = gl::Program::compute("test/fetch3d", {GL_COMPUTE_SHADER, source, {}});
    gl::Buffer out(voxels.size() * sizeof(float));
    volume.bind(0);
    out.bindBase(GL_SHADER_STORAGE_BUFFER, 1);
    program.use();
    glDispatchCompute((X + 3) / 4, (Y + 3) / 4, Z);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    EXPECT_EQ(out.download<float>(), voxels);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(GlDrawTest, IntegerAndArrayTexturesRoundTrip) {
    std::vector<std::uint32_t> ids(6 * 4 * 3);
    std::iota(ids.begin(), ids.end(), 4000000000u);
    auto ui = gl::Texture::create2DArray(GL_R32UI, 6, 4, 3);
    ui.upload(ids);
    EXPECT_EQ(ui.download<std::uint32_t>(), ids);
    std::vector<std::uint8_t> rgba(5 * 3 * 4);
    std::iota(rgba.begin(), rgba.end(), std::uint8_t{1});
    auto colour = gl::Texture::create2D(GL_RGBA8, 5, 3);
    colour.upload(rgba);
    colour.setFilter(GL_NEAREST, GL_NEAREST);
    colour.setWrap(GL_REPEAT);
    EXPECT_EQ(colour.download<std::uint8_t>(), rgba);
    EXPECT_THROW(colour.upload(std::vector<std::uint8_t>(3)), gl::GlError);
    EXPECT_THROW((void)gl::Texture::create3D(GL_R32F, 0, 1, 1), gl::GlError);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST_P(GlDrawTest, OversizedTextureThrowsGlError) {
    const auto tooBig = static_cast<int>(context().limits().max3DTextureSize) + 1;
    EXPECT_THROW((void)gl::Texture::create3D(GL_R8, tooBig, 1, 1), gl::GlError);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

MVR_INSTANTIATE_FOR_BACKENDS(GlDrawTest);

} // namespace
} // namespace mvr
