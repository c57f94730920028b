#include "render/Renderer.h"

#include "core/Error.h"
#include "core/RayGeometry.h"
#include "render/MaterialReference.h" // isTwoStepMaterialMode
#include "render/ShaderLibrary.h"
#include "render/gl/GlError.h"

#include <chrono>
#include <cmath>

namespace mvr {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

const char* fragmentFor(RenderMode m) {
    switch (m) {
    case RenderMode::NN: return "modes/nn.frag";
    case RenderMode::Preclass: return "modes/preclass.frag";
    case RenderMode::Embedded: return "modes/embedded.frag";
    case RenderMode::MIP: return "modes/mip.frag";
    default: return nullptr;
    }
}

void requireData(const Scene& s) {
    if (!s.volume || !s.embedding)
        throw InputError(s.name.empty() ? "<scene>" : s.name, "volume/embedding", "loaded scene data");
}
} // namespace

Renderer::Renderer(const gl::GlLimits& limits) : limits_(limits) {}
Renderer::~Renderer() = default;

void Renderer::releaseGl() {
    programs_.clear();
    vao_.reset();
    fbo_.reset();
    target_ = gl::Texture();
    emptyOccupancy_ = gl::Texture();
    width_ = height_ = 0;
    for (GpuTable* t : std::initializer_list<GpuTable*>{&colorTf_, &colorVolume_, &embeddingVolume_, &channelVolume_,
                                                         &ramp_, &occupancyColor_, &occupancyEmbedding_})
        t->release();
    for (GpuTable* t : std::initializer_list<GpuTable*>{&materialIds_, &materialVolume_, &cleanMaterialVolume_,
                                                         &transitions_, &mcTables_})
        t->release();
    if (fullData_) fullData_->releaseGl();
}

std::map<std::string, int> Renderer::buildCounts() const {
    return {{colorTf_.name(), colorTf_.builds()},
            {colorVolume_.name(), colorVolume_.builds()},
            {embeddingVolume_.name(), embeddingVolume_.builds()},
            {channelVolume_.name(), channelVolume_.builds()},
            {"occupancy-color", occupancyColor_.builds()},
            {"occupancy-embedding", occupancyEmbedding_.builds()},
            {"embedding-bounds", occupancyEmbedding_.boundsBuilds()},
            {materialIds_.name(), materialIds_.builds()},
            {materialVolume_.name(), materialVolume_.builds()},
            {cleanMaterialVolume_.name(), cleanMaterialVolume_.builds()},
            {transitions_.name(), transitions_.builds()},
            {mcTables_.name(), mcTables_.builds()}};
}

const gl::Program& Renderer::program(const std::string& fragment) {
    auto it = programs_.find(fragment);
    if (it != programs_.end()) return it->second;
    const ShaderLibrary& lib = ShaderLibrary::embedded();
    gl::Program p = gl::Program::graphics(fragment, lib.stage(GL_VERTEX_SHADER, "common/fullscreen.vert"),
                                          lib.stage(GL_FRAGMENT_SHADER, fragment));
    return programs_.emplace(fragment, std::move(p)).first->second;
}

void Renderer::validateFrame(const Scene& scene, const Camera& camera) const {
    const Volume& vol = *scene.volume;
    const Embedding& emb = *scene.embedding;
    emb.requireSize(vol.voxelCount());
    const std::int64_t maxExtent = std::max({vol.width(), vol.height(), vol.depth()});
    if (maxExtent > limits_.max3DTextureSize)
        throw InputError(vol.source(), "size",
                         "extents ≤ GL_MAX_3D_TEXTURE_SIZE = " + std::to_string(limits_.max3DTextureSize),
                         std::to_string(maxExtent));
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
    if (isTwoStepMaterialMode(scene.settings.mode)) return renderMaterial(scene, camera, width, height);
    if (isFullDataMode(scene.settings.mode)) return renderFullData(scene, camera, width, height, false, nullptr);
    requireData(scene);
    const RenderSettings& rs = scene.settings;
    const char* frag = fragmentFor(rs.mode);
    if (!frag)
        throw InputError(scene.name.empty() ? "<scene>" : scene.name, "settings.mode",
                         "a mode this build renders (nn, preclass, embedded, mip)",
                         std::string(renderModeName(rs.mode)));
    validateFrame(scene, camera);
    const Volume& vol = *scene.volume;
    const Embedding& emb = *scene.embedding;

    const auto t0 = Clock::now();
    prepareTarget(width, height);
    const gl::Program& p = program(frag);
    setCommonUniforms(p, scene, camera, width, height);
    const OccupancyTable* occ = nullptr;
    switch (rs.mode) {
    case RenderMode::NN:
    case RenderMode::Preclass:
        colorTf_.update(scene.tf);
        colorVolume_.update(vol, emb, colorTf_);
        occupancyColor_.updateFromColorVolume(vol, colorVolume_, Revision(colorVolume_.builds()));
        colorVolume_.texture().bind(0);
        p.setUniform("uColorVolume", 0);
        occ = &occupancyColor_;
        break;
    case RenderMode::Embedded:
        colorTf_.update(scene.tf);
        embeddingVolume_.update(vol, emb);
        occupancyEmbedding_.updateFromEmbedding(vol, emb, colorTf_);
        embeddingVolume_.texture().bind(0);
        colorTf_.texture().bind(1);
        p.setUniform("uEmbeddingVolume", 0);
        p.setUniform("uColorTf", 1);
        occ = &occupancyEmbedding_;
        break;
    case RenderMode::MIP: {
        channelVolume_.update(vol, rs.mipDimension);
        channelVolume_.texture().bind(0);
        p.setUniform("uChannelVolume", 0);
        const ValueRange r = vol.unmaskedRange(rs.mipDimension); // what shows; masked voxels are air
        p.setUniform("uChannelRange", glm::vec2(r.min, r.max));
        break;
    }
    default: break;
    }
    FrameStats st;
    if (p.hasUniform("uSkipEmpty")) {
        const bool skip = rs.emptySpaceSkipping && occ;
        p.setUniform("uSkipEmpty", skip);
        (skip ? occ->texture() : emptyOccupancy_).bind(7);
        p.setUniform("uOccupancy", 7);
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
    const gl::Program& p = program("modes/composite1d.frag");
    setCommonUniforms(p, scene, camera, width, height);
    channelVolume_.update(*scene.volume, 0);
    ramp_.update();
    channelVolume_.texture().bind(0);
    ramp_.texture().bind(1);
    p.setUniform("uChannelVolume", 0);
    p.setUniform("uRamp", 1);
    const ValueRange r = scene.volume->unmaskedRange(0);
    p.setUniform("uChannelRange", glm::vec2(r.min, r.max));
    p.setUniform("uSkipEmpty", false);
    emptyOccupancy_.bind(7);
    p.setUniform("uOccupancy", 7);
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
