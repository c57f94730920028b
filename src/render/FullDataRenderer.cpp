#include "render/FullDataRenderer.h"

#include "render/PreviewFill.h"

#include "render/FullDataBindings.h"
#include "render/ModePass.h"

#include "core/Color.h"
#include "core/Error.h"
#include "core/derived/VoxelTables.h"
#include "pipeline/ScaledVolume.h"
#include "pipeline/RayPlanner.h"
#include "render/ShaderLibrary.h"
#include "render/gl/GlError.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <unistd.h>

namespace mvr {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct GpuRay {
    float entrySpan[4];
    float dir[4];
    std::int32_t info[4];
};
static_assert(sizeof(GpuRay) == 48);

GpuRay gpuRay(const pipeline::PlannedRay& r, std::int32_t resolved, std::int64_t offset) {
    const glm::dvec3 e = r.origin + r.tEnter * r.dir;
    return {{float(e.x), float(e.y), float(e.z), float(r.tExit - r.tEnter)},
            {float(r.dir.x), float(r.dir.y), float(r.dir.z), float(r.tEnter)},
            {r.pixel, r.samples, resolved, std::int32_t(offset)}};
}

std::uint64_t bitsOf(double v) {
    std::uint64_t u;
    std::memcpy(&u, &v, sizeof u);
    return u;
}

ann::ProgressFn terminalProgress() {
    if (!::isatty(2)) return {};
    auto last = std::make_shared<std::pair<std::string, int>>("", -1);
    return [last](double f, const std::string& stage) {
        const int pct = int(f * 100.0);
        if (stage == last->first && pct == last->second) return;
        last->first = stage;
        last->second = pct;
        std::fprintf(stderr, "\r[full-data] %-20s %3d %%%s", stage.c_str(), pct, f >= 1.0 ? "\n" : "");
        std::fflush(stderr);
    };
}
} // namespace

FullDataRenderer::FullDataRenderer(const gl::GlLimits& limits, DerivedTables* tables) : limits_(limits) {
    if (!tables) {
        ownTables_ = std::make_unique<DerivedTables>();
        tables = ownTables_.get();
    }
    tables_ = tables;
    setProgress(terminalProgress());
    // One batch's positions are bound as one SSBO.
    pipeline_.setMaxPositionBytes(std::min<std::int64_t>(64ll << 20, limits.maxShaderStorageBlockSize));
}

FullDataRenderer::~FullDataRenderer() = default;

void FullDataRenderer::setProgress(ann::ProgressFn progress) {
    progress_ = progress;
    pipeline_.setProgress(std::move(progress));
}

void FullDataRenderer::releaseGl() {
    atlas_.release();
    pipeline_.setCollector(nullptr); // its program belongs to the context going away
    gpuCollector_.reset();
    if (ownTables_) ownTables_->release(); // shared tables are the renderer's to release
    batches_.clear();
    shownVersion_.clear();
    shownTarget_ = 0;
    fieldTex_ = gl::Texture();
    fieldTexKey_ = {};
    fieldRays_.clear();
    fieldRayCounts_.clear();
    fieldView_ = {};
    pendingBuf_ = gl::Buffer();
}

pipeline::ViewSpec FullDataRenderer::viewOf(const Scene& scene, const Camera& camera, int width, int height) {
    pipeline::ViewSpec v;
    v.camera = camera;
    v.width = width;
    v.height = height;
    v.clipMin = scene.settings.clipMin;
    v.clipMax = scene.settings.clipMax;
    v.step = scene.settings.stepSize;
    v.volumeSize = scene.volume->size();
    return v;
}

const gl::Program& FullDataRenderer::program(bool material, bool field) {
    const std::string defines = std::string("#define MATERIAL ") + (material ? "1" : "0") + "\n#define FIELD " +
                                (field ? "1" : "0") + "\n";
    return tables_->programs.compute("modes/full_composite.comp", defines);
}

void FullDataRenderer::updateTables(const Scene& scene, bool material) {
    DerivedTables& t = *tables_;
    if (!material) {
        t.colorTf.update(scene.tf);
        return;
    }
    t.materialIds.update(scene.tf);
    t.transitions.update(scene.tf);
    t.materialVolume.update(*scene.volume, *scene.embedding, t.materialIds);
}

FullDataRenderer::CompositeSpec FullDataRenderer::spec(const RenderSettings& s) {
    return {s.stepSize, s.ertThreshold, s.background, s.clutterRemoval};
}

FullDataRenderer::CompositorRevisions FullDataRenderer::compositorRevision(const Scene& scene, const CompositeSpec& s,
                                                                           bool material) {
    std::vector<std::uint64_t> key = {material ? 1u : 0u, bitsOf(s.step), bitsOf(s.ertThreshold)};
    std::vector<std::uint64_t> ert = key;
    if (material) {
        key.insert(key.end(), {tables_->materialIds.revision(), tables_->transitions.revision(),
                               tables_->materialVolume.revision(), s.clutterRemoval ? 1u : 0u});
        ert = key;
    } else {
        key.push_back(tables_->colorTf.revision());
        if (key != compositorKey_) {
            // Retirement depends on the TF's opacity only: a colour edit keeps every retired ray.
            std::uint64_t h = 1469598103934665603ull;
            for (const Rgba& t : tables_->colorTf.image().texels) {
                std::uint32_t a;
                std::memcpy(&a, &t.a, sizeof a);
                h = (h ^ a) * 1099511628211ull;
            }
            ert.push_back(h);
        } else {
            ert = ertKey_;
        }
    }
    if (key != compositorKey_ || !compositor_) {
        compositorKey_ = key;
        ++compositorRevision_;
        if (material)
            compositor_ = std::make_unique<pipeline::MaterialRayCompositor>(
                tables_->materialIds.image(), tables_->transitions.image(), tables_->materialVolume.data(),
                scene.volume->size(), s.clutterRemoval, s.step,
                s.ertThreshold);
        else
            compositor_ = std::make_unique<pipeline::ColorRayCompositor>(tables_->colorTf.image(), s.step, s.ertThreshold);
    }
    if (ert != ertKey_) {
        ertKey_ = ert;
        ++ertRevision_;
    }
    return {ertRevision_, compositorRevision_};
}

bool FullDataRenderer::compositesOnCpu() const {
    if (compositing_ != FullDataCompositing::Auto) return compositing_ == FullDataCompositing::Cpu;
    const std::string& r = limits_.renderer;
    return r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos ||
           r.find("swrast") != std::string::npos;
}

std::size_t FullDataRenderer::cpuTableBytes() const {
    return compositesOnCpu() && pipeline_.cache().valid() ? pipeline_.cache().memoryBytes() : 0;
}

bool FullDataRenderer::compositeBatchCpu(std::size_t b, const Scene& scene, const CompositeSpec& spec, int width,
                                         int height) {
    const pipeline::PositionCache& cache = pipeline_.cache();
    const pipeline::RayBatch& batch = cache.batches()[b];
    const glm::dvec4 bg = spec.background;
    const bool useBasis = scene.settings.mode == RenderMode::Full && basis_.usable();
    bool fresh = false;
    if (useBasis && basisVersion_[b] != cache.batchVersion(b)) {
        basis_.composite(cache, batch.rayBegin, batch.rayEnd, spec.step, spec.ertThreshold);
        basisVersion_[b] = cache.batchVersion(b);
        fresh = true;
    }
#pragma omp parallel for schedule(dynamic, 64)
    for (std::int64_t i = std::int64_t(batch.rayBegin); i < std::int64_t(batch.rayEnd); ++i) {
        const std::size_t r = std::size_t(i);
        const pipeline::PlannedRay& ray = cache.plan().rays[r];
        glm::dvec4 acc(0.0);
        if (useBasis) {
            acc = basis_.pixel(r, scene.tf);
        } else if (scene.settings.mode == RenderMode::Full) {
            acc = pipeline::compositeSolidSpan(*compositor_, cache, r);
        } else {
            acc = compositor_->composite(ray, cache.rayPositions(r), cache.resolved(r));
        }
        const int x = ray.pixel % width, y = ray.pixel / width;
        float* o = image_.data() + 4 * (std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x));
        const glm::dvec4 c = overBackground(acc, bg);
        for (int k = 0; k < 4; ++k) o[k] = float(c[k]);
    }
    return fresh;
}

void FullDataRenderer::clearTarget(const CompositeSpec& spec, gl::Texture& target) {
    const glm::vec4 bg(spec.background);
    glClearTexImage(target.id(), 0, GL_RGBA, GL_FLOAT, &bg[0]);
}

void FullDataRenderer::uploadBatch(std::size_t b) {
    const pipeline::PositionCache& cache = pipeline_.cache();
    const pipeline::RayBatch& batch = cache.batches()[b];
    BatchGpu& g = batches_[b];
    std::vector<GpuRay> rays;
    rays.reserve(batch.rays());
    for (std::size_t r = batch.rayBegin; r < batch.rayEnd; ++r) {
        const pipeline::PlannedRay& pr = cache.plan().rays[r];
        rays.push_back(gpuRay(pr, cache.resolved(r), pr.firstSample - batch.firstSample));
    }
    // Neighbouring invocations run in lock-step (SIMD lanes on llvmpipe, warps on GPUs); rays in
    // progressive order have wildly different lengths, so sort them by length: one lane's long
    // ray no longer keeps seven short ones waiting. Each ray carries its pixel, so order is free.
    std::stable_sort(rays.begin(), rays.end(), [](const GpuRay& x, const GpuRay& y) { return x.info[2] > y.info[2]; });
    if (!g.rays) {
        g.rays = gl::Buffer(rays.size() * sizeof(GpuRay));
        g.positions = gl::Buffer(std::size_t(std::max<std::int64_t>(batch.samples, 1)) * sizeof(glm::vec2));
        g.open = gl::Buffer(std::max<std::size_t>(rays.size(), 1) * sizeof(std::int32_t));
    }
    g.rays.upload(std::span<const GpuRay>(rays));
    g.positions.upload(0, std::size_t(batch.samples) * sizeof(glm::vec2), cache.positions().data() + batch.firstSample);
    g.rayCount = rays.size();
    g.version = cache.batchVersion(b);
}

TextureBinder FullDataRenderer::bindCommon(const gl::Program& p, const Scene& scene, const CompositeSpec& s,
                                           bool material, int width, int height, gl::Texture& target) {
    p.use();
    p.setUniform("uImageSize", glm::ivec2(width, height));
    p.setUniform("uStep", float(s.step));
    p.setUniform("uErtThreshold", float(s.ertThreshold));
    p.setUniform("uBackground", glm::vec4(s.background));
    const VolumeSize vs = scene.volume->size();
    p.setUniform("uVolumeSize", glm::vec3(float(vs.x), float(vs.y), float(vs.z)));
    target.bindImage(fullbind::kTarget, GL_WRITE_ONLY);
    TextureBinder binder(p);
    if (material) {
        binder.bind("uMaterialIds", tables_->materialIds.texture());
        binder.bind("uTransitions", tables_->transitions.texture());
        binder.bind("uMaterialVolume", tables_->materialVolume.texture());
        p.setUniform("uMaterialIdSize", tables_->materialIds.image().size);
        p.setUniform("uClutterRemoval", s.clutterRemoval);
    } else {
        binder.bind("uColorTf", tables_->colorTf.texture());
    }
    return binder;
}

void FullDataRenderer::fillPendingOnGpu(const std::vector<std::uint8_t>& pending, int width, int height,
                                        gl::Texture& target) {
    const std::vector<std::uint32_t> flags(pending.begin(), pending.end());
    const std::size_t bytes = flags.size() * sizeof(std::uint32_t);
    if (!pendingBuf_ || pendingBuf_.size() < bytes) pendingBuf_ = gl::Buffer(bytes);
    pendingBuf_.upload(0, bytes, flags.data());
    const gl::Program& p = tables_->programs.compute("modes/full_preview_fill.comp");
    // The composites of this step must land before the corners are read.
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    p.use();
    p.setUniform("uImageSize", glm::ivec2(width, height));
    target.bindImage(fullbind::kTarget, GL_READ_WRITE);
    pendingBuf_.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kPending);
    glDispatchCompute(GLuint((width + 7) / 8), GLuint((height + 7) / 8), 1);
}

void FullDataRenderer::compositeBatch(std::size_t b, const Scene& scene, const CompositeSpec& spec, bool material,
                                      int width, int height, gl::Texture& target) {
    const BatchGpu& g = batches_[b];
    if (!g.rays || g.rayCount == 0) return;
    const gl::Program& p = program(material, false);
    bindCommon(p, scene, spec, material, width, height, target);
    g.rays.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kRays);
    g.positions.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kPositions);
    g.open.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kOpen);
    p.setUniform("uRayCount", unsigned(g.rayCount));
    const glm::uvec2 grid = computeGrid(std::int64_t(g.rayCount), 64, limits_);
    glDispatchCompute(grid.x, grid.y, 1);
}

FullDataFrameInfo FullDataRenderer::renderStep(const Scene& scene, const Camera& camera, int width, int height,
                                               gl::Texture& target) {
    if (!scene.volume || !scene.embedding)
        throw InputError(scene.name.empty() ? "<scene>" : scene.name, "volume/embedding", "loaded scene data");
    const RenderSettings& rs = scene.settings;
    const bool material = rs.mode == RenderMode::MaterialFull;
    if (!isFullDataMode(rs.mode))
        throw InputError("<scene>", "settings.mode", "full or material-full", std::string(renderModeName(rs.mode)));
    if (target.width() != width || target.height() != height || target.internalFormat() != GL_RGBA32F)
        throw gl::GlError("FullDataRenderer: target must be an RGBA32F texture of the image size");
    updateTables(scene, material);
    if (rs.fullData.fieldFactor > 0) return renderField(scene, camera, width, height, target, material);

    FullDataFrameInfo info;
    const auto t0 = Clock::now();
    const FullDataParams& params = rs.fullData;
    if (collectorKind_ == FullDataCollector::Gpu) {
        // The values the pipeline works on (extreme ones scaled by a power of two, pipeline/ScaledVolume.h).
        atlas_.update(*pipeline::workingVolume(scene.volume), limits_);
        if (!gpuCollector_) gpuCollector_ = std::make_shared<FullDataGpuCollector>(atlas_, limits_);
        pipeline_.setCollector(gpuCollector_);
    } else {
        pipeline_.setCollector(nullptr);
    }
    info.newRun = pipeline_.prepare(scene.volume, scene.embedding, params, viewOf(scene, camera, width, height));
    const pipeline::PositionCache& cache = pipeline_.cache();
    // A kept cache after releaseGl() (its GL-side tables emptied) needs them again too.
    if (info.newRun || batches_.size() != cache.batches().size() || shownVersion_.size() != cache.batches().size()) {
        batches_.clear();
        batches_.resize(cache.batches().size());
        shownVersion_.assign(cache.batches().size(), 0);
        basisVersion_.assign(cache.batches().size(), 0);
        shownTarget_ = 0;
    }
    const CompositeSpec cs = spec(rs); // the frame's step, ERT threshold, background and clutter rule
    const CompositorRevisions rev = compositorRevision(scene, cs, material);
    pipeline_.setCompositor(compositor_.get(), rev.ert);
    const pipeline::StepReport step = pipeline_.step();
    info.pipelineMs = msSince(t0);

    const auto t1 = Clock::now();
    const bool cpu = compositesOnCpu();
    if (cpu && !material &&
        (basisTfRevision_ != scene.tf.colorRevision() || basis_.rays() != cache.plan().rays.size() ||
         basisVersion_.size() != cache.batches().size() || basisErt_ != cs.ertThreshold)) {
        // A new colour TF or a new run: the stored basis weights survive iff the basis rasters and
        // the rays are unchanged (a colour-only edit), see pipeline/ColorBasis.h. The weights
        // include early ray termination, so a new ERT threshold recomposites them.
        if (!basis_.update(scene.tf, tables_->colorTf.image().size, cache.plan().rays.size()) ||
            basisVersion_.size() != cache.batches().size() || basisErt_ != cs.ertThreshold)
            basisVersion_.assign(cache.batches().size(), 0);
        basisTfRevision_ = scene.tf.colorRevision();
        basisErt_ = cs.ertThreshold;
    }
    const std::uint64_t shownKey = rev.shown ^ (bitsOf(cs.background.r) * 3) ^ (bitsOf(cs.background.g) * 5) ^
                                   (bitsOf(cs.background.b) * 7) ^ (bitsOf(cs.background.a) * 11) ^ (cpu ? 13u : 0u);
    const bool all = shownTarget_ != target.id() || shownWidth_ != width || shownHeight_ != height ||
                     shownCompositor_ != shownKey;
    if (all) {
        if (cpu) {
            const glm::vec4 bg(cs.background);
            image_.resize(std::size_t(width) * std::size_t(height) * 4);
            for (std::size_t i = 0; i < image_.size(); i += 4) std::copy(&bg[0], &bg[0] + 4, image_.begin() + std::ptrdiff_t(i));
        } else {
            clearTarget(cs, target);
        }
        std::fill(shownVersion_.begin(), shownVersion_.end(), 0);
        shownTarget_ = target.id();
        shownWidth_ = width;
        shownHeight_ = height;
        shownCompositor_ = shownKey;
        info.recomposited = true;
    }
    for (std::size_t b = 0; b < cache.batches().size(); ++b) {
        if (cache.batchVersion(b) == shownVersion_[b]) continue;
        if (cpu) {
            info.basisBatches += compositeBatchCpu(b, scene, cs, width, height) ? 1 : 0;
        } else {
            if (batches_[b].version != cache.batchVersion(b)) uploadBatch(b);
            compositeBatch(b, scene, cs, material, width, height, target);
        }
        shownVersion_[b] = cache.batchVersion(b);
        ++info.compositedBatches;
    }
    if (all || info.compositedBatches > 0 || presentPending_) {
        // render() shows only its last step: the steps before it skip the preview and the upload
        // (one full-image pass each, which at small batches cost more than their searches).
        presentPending_ = true;
        if (!deferPresent_ || step.done || pipeline_.done()) info.previewFilled = present(width, height, target);
    }
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
    glFinish();
    info.compositeMs = msSince(t1);
    info.done = step.done || pipeline_.done();
    info.progress = pipeline_.progress();
    info.stats = pipeline_.stats();
    return info;
}

bool FullDataRenderer::present(int width, int height, gl::Texture& target) {
    presentPending_ = false;
    // Until every ray has a resolved sample, pixels still waiting show their block's corner
    // (render/PreviewFill.h) instead of stripes of background.
    const std::vector<std::uint8_t> pending = pendingPixels(pipeline_.cache(), width, height);
    // In place: a pending pixel is rewritten by its own ray's composite once that ray has a
    // resolved sample (its batch's version changes), and the fill is redone every step.
    if (compositesOnCpu()) {
        fillPendingPixels(image_.data(), width, height, pending);
        target.upload(GL_RGBA, GL_FLOAT, image_.data());
    } else if (!pending.empty()) {
        fillPendingOnGpu(pending, width, height, target);
    }
    return !pending.empty();
}

FullDataFrameInfo FullDataRenderer::render(const Scene& scene, const Camera& camera, int width, int height,
                                           gl::Texture& target) {
    FullDataFrameInfo total;
    bool first = true;
    struct Defer { // every exit (a cancel, an exception) leaves steps presenting again
        bool& flag;
        explicit Defer(bool& f) : flag(f) { flag = true; }
        ~Defer() { flag = false; }
    } defer(deferPresent_);
    for (;;) {
        FullDataFrameInfo i = renderStep(scene, camera, width, height, target);
        total.newRun = total.newRun || i.newRun;
        total.recomposited = total.recomposited || (first && i.recomposited);
        total.field = i.field;
        total.pipelineMs += i.pipelineMs;
        total.compositeMs += i.compositeMs;
        total.fieldBuildMs += i.fieldBuildMs;
        total.compositedBatches += i.compositedBatches;
        total.basisBatches += i.basisBatches;
        total.done = i.done;
        total.progress = i.progress;
        total.stats = i.stats;
        first = false;
        if (i.done || pipeline_.cancelRequested()) break;
    }
    if (presentPending_ && !total.field) { // a cancelled run: show what it has
        total.previewFilled = present(width, height, target);
        glFinish();
    }
    return total;
}

pipeline::PositionField::Key FullDataRenderer::fieldKey(const Scene& scene, const ann::ProgressFn& indexProgress) {
    const FullDataParams& params = scene.settings.fullData;
    const std::uint64_t generation = pipeline::IndexProvider::shared().get(*scene.volume, params, indexProgress).generation;
    return pipeline::PositionField::keyFor(*scene.volume, *scene.embedding, params, params.fieldFactor, generation);
}

FullDataFrameInfo FullDataRenderer::renderField(const Scene& scene, const Camera& camera, int width, int height,
                                                gl::Texture& target, bool material) {
    FullDataFrameInfo info;
    info.field = true;
    const FullDataParams& params = scene.settings.fullData;
    const auto t0 = Clock::now();
    const auto key = fieldKey(scene, progress_);
    if (!field_.valid() || !(field_.key() == key)) {
        // (Not when a host adopted the field: then the resources for building it are not needed.)
        fieldResources_.update(*scene.volume, *scene.embedding, params, progress_);
        std::atomic<bool> never{false};
        field_.build(*scene.volume, *scene.embedding, params, params.fieldFactor, fieldResources_, progress_, &never);
        info.fieldBuildMs = msSince(t0);
        info.newRun = true;
    }
    if (!fieldTex_ || !(fieldTexKey_ == key)) {
        const glm::ivec3 s = field_.size();
        fieldTex_ = gl::Texture::create3D(GL_RGBA32F, s.x, s.y, s.z);
        fieldTex_.setFilter(GL_LINEAR, GL_LINEAR);
        fieldTex_.setWrap(GL_CLAMP_TO_EDGE);
        fieldTex_.upload(GL_RGBA, GL_FLOAT, field_.data().data());
        fieldTexKey_ = key;
    }
    const auto t1 = Clock::now();
    const pipeline::ViewSpec view = viewOf(scene, camera, width, height);
    if (fieldRays_.empty() || !(view == fieldView_)) {
        fieldPlan_ = pipeline::RayPlanner::plan(view);
        fieldView_ = view;
        fieldRays_.clear();
        fieldRayCounts_.clear();
        const std::size_t perChunk =
            std::size_t(std::max<std::int64_t>(1, limits_.maxShaderStorageBlockSize / std::int64_t(sizeof(GpuRay))));
        for (std::size_t b = 0; b < fieldPlan_.rays.size(); b += perChunk) {
            const std::size_t e = std::min(fieldPlan_.rays.size(), b + perChunk);
            std::vector<GpuRay> rays;
            rays.reserve(e - b);
            for (std::size_t r = b; r < e; ++r) rays.push_back(gpuRay(fieldPlan_.rays[r], fieldPlan_.rays[r].samples, 0));
            fieldRays_.push_back(gl::Buffer::fromVector(rays));
            fieldRayCounts_.push_back(e - b);
        }
    }
    const CompositeSpec cs = spec(scene.settings);
    clearTarget(cs, target);
    const gl::Program& p = program(material, true);
    TextureBinder binder = bindCommon(p, scene, cs, material, width, height, target);
    binder.bind("uField", fieldTex_);
    gl::Buffer open(sizeof(std::int32_t) * std::max<std::size_t>(1, fieldRayCounts_.empty() ? 1 : *std::max_element(fieldRayCounts_.begin(), fieldRayCounts_.end())));
    open.bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kOpen);
    for (std::size_t c = 0; c < fieldRays_.size(); ++c) {
        fieldRays_[c].bindBase(GL_SHADER_STORAGE_BUFFER, fullbind::kRays);
        p.setUniform("uRayCount", unsigned(fieldRayCounts_[c]));
        const glm::uvec2 grid = computeGrid(std::int64_t(fieldRayCounts_[c]), 64, limits_);
        glDispatchCompute(grid.x, grid.y, 1);
    }
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
    glFinish();
    shownTarget_ = 0; // the cached-position image is no longer what the target shows
    info.compositeMs = msSince(t1);
    info.done = true;
    info.progress = 1.0;
    info.recomposited = true;
    return info;
}

} // namespace mvr
