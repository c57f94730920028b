#pragma once
// Modes `full` and `material-full` on the GPU (docs/decisions.md K6, D7–D9): drives a
// pipeline::FullDataPipeline (positions per camera and viewport, progressive, cancellable) and
// composites its cached positions with a compute pass (shaders/modes/full_composite.comp) into
// the renderer's RGBA32F target. A TF edit (or full ↔ material-full) re-composites from the cache
// without a new search; a camera, size, clip, step, data or parameter change starts a new run.
// With FullDataParams::fieldFactor = s the camera-independent PositionField is built once and
// every frame samples it along the rays (no search per frame).
//
// Progressive use (Qt host): call renderStep() once per frame until FullDataFrameInfo::done;
// every call first re-plans if the view changed, so a resize or camera move during a run never
// composites stale pixel lists (docs/decisions.md D9). Headless: render() steps to the end.
// Needs the GL context current for every call.
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "pipeline/ColorBasis.h"
#include "pipeline/ColorRayCompositor.h"
#include "pipeline/FullDataPipeline.h"
#include "pipeline/MaterialRayCompositor.h"
#include "pipeline/PositionField.h"
#include "render/DerivedTables.h"
#include "render/FullDataAtlas.h"
#include "render/FullDataGpuCollector.h"
#include "render/VolumeTables.h"
#include "render/gl/Buffer.h"
#include "render/gl/GlLimits.h"
#include "render/gl/Program.h"
#include "render/gl/Texture.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mvr {

class TextureBinder;

enum class FullDataCollector { Cpu, Gpu };
// Where cached positions are composited into the image. Auto: the GPU, except on a software
// rasteriser (llvmpipe, softpipe, swrast), where the CPU compositor on the host's cores is
// faster than the same work in the rasteriser's compute shaders (measured ≈ 3× on 2 cores).
enum class FullDataCompositing { Auto, Gpu, Cpu };

struct FullDataFrameInfo {
    bool newRun = false;        // this call started a new run (view, data or parameters changed)
    bool done = false;          // every ray complete (the image is final)
    bool recomposited = false;  // the whole image was re-composited (TF or mode edit, new target)
    bool field = false;         // rendered from the position field
    bool previewFilled = false; // pixels still waiting show their block's corner (PreviewFill.h)
    double pipelineMs = 0.0;    // neighbour searches etc. of this call
    double compositeMs = 0.0;   // GPU compositing (+ uploads) of this call
    double fieldBuildMs = 0.0;  // position field built in this call
    std::size_t compositedBatches = 0;
    // CPU compositing of `full`: batches whose per-region colour weights were composited anew
    // (0 for a colour-only TF edit: its image is a weighted sum per pixel).
    std::size_t basisBatches = 0;
    double progress = 0.0;
    pipeline::PipelineStats stats; // of the current run
};

class FullDataRenderer {
public:
    // `tables`: the renderer's derived-resource cache (Renderer passes its own, so buildCounts()
    // covers the full-data modes and the material tables are shared with material-nn & co);
    // nullptr = a cache of its own (tests that drive this class alone).
    explicit FullDataRenderer(const gl::GlLimits& limits, DerivedTables* tables = nullptr);
    ~FullDataRenderer();

    // Steps the run to completion (or until cancelled) and composites into `target`, which must
    // be an RGBA32F width×height texture.
    FullDataFrameInfo render(const Scene& scene, const Camera& camera, int width, int height, gl::Texture& target);
    // One progressive step: (re)prepare, process one batch, composite what changed.
    FullDataFrameInfo renderStep(const Scene& scene, const Camera& camera, int width, int height,
                                 gl::Texture& target);

    void setCollector(FullDataCollector c) { collectorKind_ = c; }
    FullDataCollector collector() const { return collectorKind_; }
    void setCompositing(FullDataCompositing c) { compositing_ = c; }
    bool compositesOnCpu() const;
    // Bytes of what the CPU compositor reads where a GPU would read GL buffers: the cached
    // per-sample positions (and the per-ray arrays) when compositesOnCpu(), else 0 (the GPU
    // path's copies are gl::Buffers, counted by gl::liveGpuBytes). For the memory budget of
    // `mvr bench` (src/bench/README.md).
    std::size_t cpuTableBytes() const;
    // (fraction, stage) of index builds, field builds and runs; default: a line on stderr when
    // stderr is a terminal.
    void setProgress(ann::ProgressFn progress);
    void requestCancel() { pipeline_.requestCancel(); }
    pipeline::FullDataPipeline& pipeline() { return pipeline_; }
    const pipeline::PositionField& field() const { return field_; }
    // The key of the position field the scene's settings ask for (its index must be obtainable:
    // this asks pipeline::IndexProvider::shared() for it). A host that builds the field elsewhere
    // (the studio, on a worker thread) hands it over with adoptField; render() then uses it
    // instead of building it inside the frame when field().key() is this key.
    static pipeline::PositionField::Key fieldKey(const Scene& scene, const ann::ProgressFn& indexProgress = {});
    void adoptField(pipeline::PositionField field) { field_ = std::move(field); }
    // Something else drew into the target (the Renderer's other modes share it): the next frame
    // clears and composites every batch again.
    void targetOverwritten() { shownTarget_ = 0; }
    void releaseGl();

    static pipeline::ViewSpec viewOf(const Scene& scene, const Camera& camera, int width, int height);

private:
    struct BatchGpu {
        gl::Buffer rays, positions, open;
        std::uint64_t version = 0;
        std::size_t rayCount = 0;
    };
    const gl::Program& program(bool material, bool field);
    void updateTables(const Scene& scene, bool material);
    // Revisions of what decides early ray termination (`ert`: for `full` only the TF's opacity) and
    // of what the image shows (`shown`: every input of the compositing).
    struct CompositorRevisions {
        std::uint64_t ert = 0, shown = 0;
    };
    // What every composite of one frame depends on besides the positions and the TF tables: built
    // once per frame from the settings (spec()) and handed to each stage — the compositor, CPU and
    // GPU compositing, clearing, the key of the image shown — so no stage reads the settings itself.
    struct CompositeSpec {
        double step = 0.5, ertThreshold = 0.99;
        glm::dvec4 background{0.0, 0.0, 0.0, 1.0};
        bool clutterRemoval = false;
    };
    static CompositeSpec spec(const RenderSettings& s);
    CompositorRevisions compositorRevision(const Scene& scene, const CompositeSpec& spec, bool material);
    // Returns whether the batch's colour-basis weights were composited anew.
    bool compositeBatchCpu(std::size_t b, const Scene& scene, const CompositeSpec& spec, int width, int height);
    void uploadBatch(std::size_t b);
    // The composited batches onto `target`: the preview fill of pixels still waiting and, on the
    // CPU path, the image upload. True when some pixels were preview-filled.
    bool present(int width, int height, gl::Texture& target);
    void compositeBatch(std::size_t b, const Scene& scene, const CompositeSpec& spec, bool material, int width,
                        int height, gl::Texture& target);
    void fillPendingOnGpu(const std::vector<std::uint8_t>& pending, int width, int height, gl::Texture& target);
    // Binds what every full-data composite reads; the binder hands out the next texture units.
    TextureBinder bindCommon(const gl::Program& p, const Scene& scene, const CompositeSpec& spec, bool material,
                             int width, int height,
                    gl::Texture& target);
    FullDataFrameInfo renderField(const Scene& scene, const Camera& camera, int width, int height,
                                  gl::Texture& target, bool material);
    static void clearTarget(const CompositeSpec& spec, gl::Texture& target);

    gl::GlLimits limits_;
    pipeline::FullDataPipeline pipeline_;
    ann::ProgressFn progress_;
    FullDataCollector collectorKind_ = FullDataCollector::Cpu;
    FullDataAtlas atlas_;
    std::shared_ptr<FullDataGpuCollector> gpuCollector_;

    // The TF tables (GPU textures and the CPU images the CPU compositors read): the renderer's cache.
    std::unique_ptr<DerivedTables> ownTables_;
    DerivedTables* tables_ = nullptr;
    std::unique_ptr<pipeline::RayCompositor> compositor_;
    std::vector<std::uint64_t> compositorKey_, ertKey_;
    std::uint64_t compositorRevision_ = 0, ertRevision_ = 0;
    FullDataCompositing compositing_ = FullDataCompositing::Auto;
    std::vector<float> image_; // CPU compositing: the image, GL row order
    gl::Buffer pendingBuf_;
    // CPU compositing of `full`: per-ray weights of each region's colour, so a colour-only TF
    // edit costs M multiply-adds per pixel (pipeline/ColorBasis.h); valid per batch while the
    // batch's positions have the version recorded here.
    pipeline::ColorBasis basis_;
    Revision basisTfRevision_ = 0;
    double basisErt_ = -1.0; // the ERT threshold the basis weights were composited with
    std::vector<std::uint64_t> basisVersion_;

    // What the target currently shows.
    std::vector<BatchGpu> batches_;
    const pipeline::RayPlan* plannedFor_ = nullptr;
    std::uint64_t shownCompositor_ = 0;
    GLuint shownTarget_ = 0;
    int shownWidth_ = 0, shownHeight_ = 0;
    std::vector<std::uint64_t> shownVersion_;
    bool deferPresent_ = false;  // inside render(): only the last step presents
    bool presentPending_ = false; // composited since the last present()

    // Field path.
    pipeline::SearchResources fieldResources_;
    pipeline::PositionField field_;
    gl::Texture fieldTex_;
    pipeline::PositionField::Key fieldTexKey_;
    pipeline::ViewSpec fieldView_;
    pipeline::RayPlan fieldPlan_;
    std::vector<gl::Buffer> fieldRays_;
    std::vector<std::size_t> fieldRayCounts_;
};

} // namespace mvr
