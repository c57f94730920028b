#pragma once
// The one renderer every host shares (docs/architecture.md). It needs a current
// GL 4.5 core context whose functions were loaded (HeadlessContext or Qt), reads the Scene, and
// renders one pass per mode into a float target; the host reads the image back or blits it.
#include "core/Camera.h"
#include "core/Scene.h"
#include "core/io/Png.h"
#include "render/FullDataRenderer.h" // full-data modes (full, material-full)
#include "render/DerivedTables.h"
#include "render/gl/Framebuffer.h"
#include "render/gl/GlLimits.h"
#include "render/gl/Program.h"
#include "render/gl/VertexArray.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mvr {

class ShaderLibrary;

struct FrameStats {
    double cpuPrepareMs = 0.0; // table updates (CPU work + uploads)
    double gpuMs = 0.0;        // the ray-casting pass (glFinish-bounded wall time)
    std::int64_t bricks = 0, occupiedBricks = 0;
};

// A pass that is not a scene mode: the plain 1-D TF composite used as the benchmark's baseline.
enum class BaselinePass { Composite1D };

class Renderer {
public:
    explicit Renderer(const gl::GlLimits& limits);
    ~Renderer();

    // Renders `scene` (its settings.mode) seen by `camera` into the internal width×height float
    // target. Throws InputError for a scene the mode cannot render (missing data, too large for
    // the GL limits) and gl::GlError for GL failures.
    FrameStats render(const Scene& scene, const Camera& camera, int width, int height);
    FrameStats renderBaseline(const Scene& scene, const Camera& camera, int width, int height, BaselinePass pass);
    // Full-data modes (full, material-full; FullDataRendererBridge.cpp): render() runs their
    // pipeline to completion; a host that wants progressive display calls renderStep() once per
    // frame until *done (for the other modes it is render()). fullData() gives the pipeline's
    // settings: collector, progress callback, cancellation.
    FrameStats renderStep(const Scene& scene, const Camera& camera, int width, int height, bool* done = nullptr);
    FullDataRenderer& fullData();

    // The last frame: straight RGBA floats (row 0 = top) and 8-bit (rounded, clamped).
    std::vector<float> readFloat() const;
    io::Image8 readImage() const;
    const gl::Texture& colorTarget() const { return target_; }

    // How often each GPU table was (re)built; for tests of the on-demand rule.
    std::map<std::string, int> buildCounts() const;

    // Drops every GL resource (call with the context current, e.g. before Qt replaces it).
    void releaseGl();

    // The memory a frame's per-voxel tables may take (default: this machine's physical memory). A
    // volume whose largest per-voxel table (kTableBytesPerVoxel) exceeds it is refused with an
    // InputError naming the region options that make it fit. Hosts and tests may lower it.
    static constexpr std::int64_t kTableBytesPerVoxel = 16; // RGBA32F, the colour and embedding tables
    void setMemoryBudget(std::int64_t bytes) { memoryBudget_ = bytes; }
    std::int64_t memoryBudget() const { return memoryBudget_; }

private:
    const gl::Program& program(const std::string& fragment, const ShaderLibrary& lib);
    // Data sizes against each other and the GL limits, settings, camera (InputError naming them).
    void validateFrame(const Scene& scene, const Camera& camera) const;
    void prepareTarget(int width, int height);
    void setCommonUniforms(const gl::Program& p, const Scene& s, const Camera& c, int w, int h);
    FrameStats draw(const gl::Program& p);
    FrameStats renderFullData(const Scene& scene, const Camera& camera, int width, int height, bool step, bool* done);

    gl::GlLimits limits_;
    std::int64_t memoryBudget_;
    std::unique_ptr<gl::VertexArray> vao_;
    std::unique_ptr<gl::Framebuffer> fbo_;
    gl::Texture target_;
    int width_ = 0, height_ = 0;

    DerivedTables tables_; // what the fragment passes build (ModePass::bind)
    gl::Texture emptyOccupancy_;

    // The full-data modes (created on first use).
    std::unique_ptr<FullDataRenderer> fullData_;
};

} // namespace mvr
