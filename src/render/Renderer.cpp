#include "render/Renderer.h"

#include "core/Error.h"
#include "core/RayGeometry.h"
#include "core/derived/VoxelTables.h"
#include "render/ModePass.h"
#include "render/ShaderLibrary.h"
#include "render/gl/GlError.h"

#include <chrono>
#include <unistd.h>
#include <cmath>
#include <limits>

namespace mvr {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void requireData(const Scene& s) {
    if (!s.volume || !s.embedding)
        throw InputError(s.name.empty() ? "<scene>" : s.name, "volume/embedding", "loaded scene data");
}
} // namespace

namespace {
std::int64_t physicalMemoryBytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && pageSize > 0 ? std::int64_t(pages) * pageSize : std::numeric_limits<std::int64_t>::max();
}
} // namespace

Renderer::Renderer(const gl::GlLimits& limits) : limits_(limits), memoryBudget_(physicalMemoryBytes()) {}
Renderer::~Renderer() = default;

void Renderer::releaseGl() {
    vao_.reset();
    fbo_.reset();
    target_ = gl::Texture();
    emptyOccupancy_ = gl::Texture();
    width_ = height_ = 0;
    tables_.release();
    if (fullData_) fullData_->releaseGl();
}

std::map<std::string, int> Renderer::buildCounts() const { return tables_.buildCounts(); }

const gl::Program& Renderer::program(const std::string& fragment, const ShaderLibrary& lib) {
    return tables_.programs.graphics(fragment, lib);
}

void Renderer::validateFrame(const Scene& scene, const Camera& camera) const {
    const Volume& vol = *scene.volume;
    const Embedding& emb = *scene.embedding;
    emb.requireSize(vol.voxelCount());
    const std::int64_t maxExtent = std::max({vol.width(), vol.height(), vol.depth()});
    if (maxExtent > limits_.max3DTextureSize)
        throw InputError(vol.source(), "size",
                         "extents ≤ GL_MAX_3D_TEXTURE_SIZE = " + std::to_string(limits_.max3DTextureSize) +
                             " (show a part or a coarser level: the scene's volume.region, mvr render --roi / "
                             "--downsample " + std::to_string((maxExtent + limits_.max3DTextureSize - 1) / limits_.max3DTextureSize) + ")",
                         std::to_string(maxExtent));
    const std::int64_t tableBytes = vol.voxelCount() * kTableBytesPerVoxel;
    if (tableBytes > memoryBudget_) {
        int f = 1; // the reduction factor whose tables fit: voxels / f³
        while (f < VolumeRegion::kMaxDownsample && tableBytes > memoryBudget_ * std::int64_t(f) * f * f) ++f;
        throw InputError(vol.source(), "size",
                         "a volume whose per-voxel tables (" + std::to_string(kTableBytesPerVoxel) +
                             " bytes a voxel) fit the memory budget of " + std::to_string(memoryBudget_) +
                             " bytes (show a part or a coarser level: the scene's volume.region, mvr render --roi / "
                             "--downsample " + std::to_string(f) + ")",
                         std::to_string(vol.voxelCount()) + " voxels, " + std::to_string(tableBytes) + " bytes of table");
    }
    scene.settings.validate(scene.name, vol.dims());
    camera.validate();
}

void Renderer::prepareTarget(int width, int height) {
    if (width < 1 || height < 1 || width > limits_.maxTextureSize || height > limits_.maxTextureSize)
        throw InputError("<render>", "size",
                         "an image size in [1, " + std::to_string(limits_.maxTextureSize) + "] per axis",
                         std::to_string(width) + "x" + std::to_string(height));
    if (!vao_) vao_ = std::make_unique<gl::VertexArray>();
    if (!fbo_) fbo_ = std::make_unique<gl::Framebuffer>();
    if (!target_ || width != width_ || height != height_) {
        target_ = gl::Texture::create2D(GL_RGBA32F, width, height);
        target_.setFilter(GL_NEAREST, GL_NEAREST);
        fbo_->attachColor(0, target_);
        fbo_->checkComplete("render target");
        width_ = width;
        height_ = height;
    }
    if (!emptyOccupancy_) {
        const std::uint8_t one = 1;
        emptyOccupancy_ = gl::Texture::create3D(GL_R8UI, 1, 1, 1);
        emptyOccupancy_.setFilter(GL_NEAREST, GL_NEAREST);
        emptyOccupancy_.upload(GL_RED_INTEGER, GL_UNSIGNED_BYTE, &one);
    }
}

void Renderer::setCommonUniforms(const gl::Program& p, const Scene& s, const Camera& c, int w, int h) {
    const glm::dvec3 f = glm::normalize(c.target - c.eye);
    const glm::dvec3 r = glm::normalize(glm::cross(f, c.up));
    const glm::dvec3 u = glm::cross(r, f);
    const double tanHalf = std::tan(glm::radians(c.fovYDeg) * 0.5);
    const double aspect = double(w) / double(h);
    const VolumeSize vs = s.volume->size();
    const glm::dvec3 size(vs.x, vs.y, vs.z);
    const ClipBox box = clipBoxVoxels(size, s.settings.clipMin, s.settings.clipMax);
    p.use();
    p.setUniform("uEye", glm::vec3(c.eye));
    p.setUniform("uForward", glm::vec3(f));
    p.setUniform("uRight", glm::vec3(r * (tanHalf * aspect)));
    p.setUniform("uUpScaled", glm::vec3(u * tanHalf));
    p.setUniform("uNear", float(c.nearPlane));
    p.setUniform("uViewport", glm::vec2(float(w), float(h)));
    p.setUniform("uBoxLo", glm::vec3(box.lo));
    p.setUniform("uBoxHi", glm::vec3(box.hi));
    p.setUniform("uVolumeSize", glm::vec3(size));
    p.setUniform("uStep", float(s.settings.stepSize));
    p.setUniform("uErtThreshold", float(s.settings.ertThreshold));
    p.setUniform("uBackground", glm::vec4(s.settings.background));
}

FrameStats Renderer::draw(const gl::Program& p) {
    (void)p;
    FrameStats st;
    // Another mode draws into the target the full-data modes composite into: their next frame
    // must composite everything again, not only what changed (it showed this mode's image).
    if (fullData_) fullData_->targetOverwritten();
    fbo_->bind();
    glViewport(0, 0, width_, height_);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glFinish();
    const auto t0 = Clock::now();
    vao_->drawFullScreenTriangle();
    glFinish();
    st.gpuMs = msSince(t0);
    return st;
}

FrameStats Renderer::render(const Scene& scene, const Camera& camera, int width, int height) {
    const RenderSettings& rs = scene.settings;
    if (isFullDataMode(rs.mode)) return renderFullData(scene, camera, width, height, false, nullptr);
    requireData(scene);
    const ModePass* pass = modePass(rs.mode);
    if (!pass)
        throw InputError(scene.name.empty() ? "<scene>" : scene.name, "settings.mode",
                         "a mode this build renders (" + renderModeChoices(", ") + ")",
                         std::string(renderModeName(rs.mode)));
    validateFrame(scene, camera);

    const auto t0 = Clock::now();
    prepareTarget(width, height);
    const gl::Program& p = program(pass->fragment(rs), pass->shaders());
    setCommonUniforms(p, scene, camera, width, height);
    TextureBinder binder(p);
    const OccupancyTable* occ = pass->bind(tables_, scene, binder);
    FrameStats st;
    if (p.hasUniform("uSkipEmpty")) {
        const bool skip = rs.emptySpaceSkipping && occ;
        p.setUniform("uSkipEmpty", skip);
        binder.bind("uOccupancy", skip ? occ->texture() : emptyOccupancy_);
        p.setUniform("uBrickSize", float(occ ? occ->grid().brickSize : 1));
        if (occ) {
            st.bricks = occ->grid().count();
            st.occupiedBricks = occ->grid().occupiedCount();
        }
    }
    const double prepare = msSince(t0);
    const FrameStats d = draw(p);
    st.cpuPrepareMs = prepare;
    st.gpuMs = d.gpuMs;
    return st;
}

FrameStats Renderer::renderBaseline(const Scene& scene, const Camera& camera, int width, int height, BaselinePass) {
    requireData(scene);
    const auto t0 = Clock::now();
    prepareTarget(width, height);
    const gl::Program& p = program("modes/composite1d.frag", ShaderLibrary::embedded());
    setCommonUniforms(p, scene, camera, width, height);
    tables_.channelVolume.update(*scene.volume, 0);
    tables_.ramp.update();
    TextureBinder binder(p);
    binder.bind("uChannelVolume", tables_.channelVolume.texture());
    binder.bind("uRamp", tables_.ramp.texture());
    const ValueRange r = scene.volume->unmaskedRange(0);
    const double s = channelScale(*scene.volume, 0); // the table's scale (VoxelTables.h)
    p.setUniform("uChannelRange", glm::vec2(float(r.min * s), float(r.max * s)));
    p.setUniform("uSkipEmpty", false);
    binder.bind("uOccupancy", emptyOccupancy_);
    p.setUniform("uBrickSize", 1.f);
    const double prepare = msSince(t0);
    FrameStats st = draw(p);
    st.cpuPrepareMs = prepare;
    return st;
}

std::vector<float> Renderer::readFloat() const {
    if (!fbo_ || !target_) throw gl::GlError("Renderer::readFloat: nothing rendered yet");
    std::vector<float> rows = fbo_->readPixelsRgba32f(0, 0, 0, width_, height_);
    // GL rows are bottom-up; images are top-down.
    std::vector<float> out(rows.size());
    const std::size_t stride = std::size_t(width_) * 4;
    for (int y = 0; y < height_; ++y)
        std::copy_n(rows.data() + std::size_t(height_ - 1 - y) * stride, stride, out.data() + std::size_t(y) * stride);
    return out;
}

io::Image8 Renderer::readImage() const {
    const std::vector<float> f = readFloat();
    io::Image8 img;
    img.width = width_;
    img.height = height_;
    img.rgba.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
        const float v = std::isfinite(f[i]) ? std::clamp(f[i], 0.f, 1.f) : 0.f;
        img.rgba[i] = std::uint8_t(std::lround(v * 255.f));
    }
    return img;
}

} // namespace mvr
