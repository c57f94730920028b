// Renderer: the full-data modes (full, material-full). Kept in its own file so Renderer.cpp only
// dispatches to it; the work happens in FullDataRenderer (GPU) and mvr::pipeline (CPU).
#include "render/FullDataRenderer.h"
#include "render/Renderer.h"

#include "core/Error.h"

#include <chrono>

namespace mvr {

FullDataRenderer& Renderer::fullData() {
    if (!fullData_) fullData_ = std::make_unique<FullDataRenderer>(limits_, &tables_); // one resource cache
    return *fullData_;
}

FrameStats Renderer::renderStep(const Scene& scene, const Camera& camera, int width, int height, bool* done) {
    if (isFullDataMode(scene.settings.mode)) return renderFullData(scene, camera, width, height, true, done);
    if (done) *done = true;
    return render(scene, camera, width, height);
}

FrameStats Renderer::renderFullData(const Scene& scene, const Camera& camera, int width, int height, bool step,
                                    bool* done) {
    const std::string name = scene.name.empty() ? "<scene>" : scene.name;
    if (!scene.volume || !scene.embedding) throw InputError(name, "volume/embedding", "loaded scene data");
    validateFrame(scene, camera); // sizes against each other and the GL limits, settings, camera
    prepareTarget(width, height);
    FullDataRenderer& full = fullData();
    const FullDataFrameInfo info =
        step ? full.renderStep(scene, camera, width, height, target_) : full.render(scene, camera, width, height, target_);
    if (done) *done = info.done;
    FrameStats st;
    st.cpuPrepareMs = info.pipelineMs + info.fieldBuildMs;
    st.gpuMs = info.compositeMs;
    return st;
}

} // namespace mvr
