#pragma once
// A scene's render session, for any host (mvr-studio's view, the ManiVault view, tests): decides
// when a frame must be drawn (only when something it depends on changed, or while a progressive
// full-data run has steps left), runs the background work of the full-data modes — the neighbour
// index and the position field are built on worker threads, cancellable — and reports progress,
// readiness and errors through plain callbacks. No Qt: a host forwards the callbacks to its UI
// (a status bar, a ManiVault task, a terminal) and calls frame() whenever it may draw.
//
// Threads: frame(), cancel() and reset() are called on the host's GL thread (the renderer's context
// current); every callback runs on that thread, inside one of those calls — progress of a worker
// job is handed over at the next frame() (hosts poll every pollIntervalMs() while waiting).
#include "core/Camera.h"
#include "core/RenderSettings.h"
#include "core/Revision.h"
#include "core/Scene.h"
#include "pipeline/PositionField.h"
#include "render/Renderer.h"

#include <atomic>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mvr {

struct SessionFrame {
    bool rendered = false; // a frame or a progressive step was drawn into the renderer's target
    FrameStats stats;
};

class RenderSession {
public:
    // `fraction` 0 … 1 of `stage`: "index" then "index:<stage>" while the neighbour index is
    // obtained, "field" / "<stage>" while the position field is built, "positions" (fraction of the
    // run's planned samples, non-decreasing within a run, 1 when the image is final).
    using ProgressFn = std::function<void(double fraction, const std::string& stage)>;
    using RunningFn = std::function<void(bool running)>;

    RenderSession();
    // Cancels the worker jobs (at their next progress report; nothing half-built is kept) and waits.
    ~RenderSession();
    RenderSession(const RenderSession&) = delete;
    RenderSession& operator=(const RenderSession&) = delete;

    void onProgress(ProgressFn f) { progressFn_ = std::move(f); }
    void onRunningChanged(RunningFn f) { runningFn_ = std::move(f); }

    // The renderer frames go to (the host owns it with its GL context). attach() forgets the last
    // frame; detach() before the renderer goes (GL context lost). Jobs keep running meanwhile.
    void attach(Renderer* renderer);
    void detach();

    // Draws when the frame key (data and TF revisions, settings, camera, size) changed, or one
    // progressive step while a run is going. Errors do not throw: they end the run and show in
    // error() until the next change. Throws only std::logic_error without an attached renderer.
    SessionFrame frame(const Scene& scene, const Camera& camera, int width, int height);
    // True while the host should call frame() again (a run has steps left or waits for a job).
    bool wantsFrame() const { return running_ && !cancelled_; }
    // How long to wait before that call: a step goes at once, a job is polled every 30 ms.
    int pollIntervalMs() const { return waitingForIndex_ || waitingForField_ ? 30 : 0; }
    // Stops the run after the step in progress (the partial image stays); a running index job
    // finishes unseen (the next run uses its index), a field job stops. The next change restarts.
    void cancel();
    // Forgets the last frame (no data, another scene): the next frame() renders, any run stops.
    void reset();

    bool running() const { return running_; }
    bool waitingForIndex() const { return waitingForIndex_; }
    bool waitingForField() const { return waitingForField_; }
    bool hasFrame() const { return frameValid_; }
    const std::string& error() const { return error_; }
    // The exception behind error() (null when none), for hosts that report errors by type (the CLI's
    // exit code: 2 for bad input, 1 otherwise).
    std::exception_ptr errorException() const { return errorException_; }
    double progress() const { return progress_; }
    const std::string& stage() const { return stage_; }
    int renderCount() const { return renderCount_; }    // frames and steps drawn
    int renderAttempts() const { return renderAttempts_; }
    int stepCount() const { return stepCount_; }        // progressive steps drawn

private:
    struct FrameKey { // everything a frame depends on
        Revision volume = 0, embedding = 0, color = 0, material = 0, transition = 0;
        RenderSettings settings;
        Camera camera;
        int width = 0, height = 0;
        bool operator==(const FrameKey&) const = default;
    };
    struct IndexKey { // what a new neighbour index (seconds to build) depends on
        Revision volume = 0;
        std::string index;     // pipeline::IndexProvider::identity: backend and build parameters
        FullDataParams params; // what a job for it is started with (search-only fields do not count)
        bool operator==(const IndexKey& o) const { return volume == o.volume && index == o.index; }
    };
    // A worker job's progress reports, handed to the host's thread in order at the next frame()
    // (every one: a host counting the stages' intermediate reports sees them all; at most kMax are
    // kept between two frames, the oldest dropped first).
    struct JobProgress {
        static constexpr std::size_t kMax = 1024;
        std::mutex mutex;
        std::vector<std::pair<double, std::string>> pending;
    };

    void renderFrame(const Scene& scene, const FrameKey& key);
    bool indexReady(const Scene& scene, const IndexKey& key);
    bool fieldReady(const Scene& scene);
    bool fieldJobStopped();
    ann::ProgressFn jobProgress(std::shared_ptr<std::atomic<bool>> cancel, std::string prefix);
    void deliverJobProgress();
    void setRunning(bool on);
    void fail(const std::exception& e);
    void report(double fraction, const std::string& stage);

    Renderer* renderer_ = nullptr;
    ProgressFn progressFn_;
    RunningFn runningFn_;
    FrameKey lastKey_;
    bool keyValid_ = false, frameValid_ = false;
    int renderCount_ = 0, renderAttempts_ = 0, stepCount_ = 0;
    FrameStats lastStats_;
    std::string error_;
    std::exception_ptr errorException_;
    bool running_ = false;
    bool cancelled_ = false; // by the host, until the next change
    double progress_ = 0.0;
    std::string stage_;

    IndexKey indexKey_; // of the last step
    bool indexKeyValid_ = false;
    std::future<void> indexJob_;
    IndexKey indexJobKey_;
    std::shared_ptr<std::atomic<bool>> indexJobCancel_;
    bool waitingForIndex_ = false;
    std::future<std::shared_ptr<pipeline::PositionField>> fieldJob_;
    pipeline::PositionField::Key fieldJobKey_;
    std::shared_ptr<std::atomic<bool>> fieldJobCancel_;
    bool waitingForField_ = false;
    std::shared_ptr<JobProgress> jobProgress_ = std::make_shared<JobProgress>();
};

} // namespace mvr
