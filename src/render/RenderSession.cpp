#include "render/RenderSession.h"

#include "ann/ProgressReporter.h"
#include "pipeline/SearchResources.h"
#include "render/FullDataRenderer.h"

#include <chrono>
#include <stdexcept>

namespace mvr {

namespace {
// A finished job whose result nobody wants any more: collect it, errors (a cancel) included.
template <class T> void discard(std::future<T>& job) {
    try {
        job.get();
    } catch (const std::exception&) {
    }
}

template <class T> bool finished(const std::future<T>& f) {
    return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}
} // namespace

RenderSession::RenderSession() = default;

RenderSession::~RenderSession() {
    if (indexJobCancel_) *indexJobCancel_ = true;
    if (fieldJobCancel_) *fieldJobCancel_ = true;
    if (indexJob_.valid()) indexJob_.wait();
    if (fieldJob_.valid()) fieldJob_.wait();
}

void RenderSession::attach(Renderer* renderer) {
    renderer_ = renderer;
    keyValid_ = frameValid_ = false;
    if (renderer_)
        renderer_->fullData().setProgress([this](double f, const std::string& stage) { report(f, stage); });
}

void RenderSession::detach() {
    if (renderer_) renderer_->fullData().setProgress({});
    renderer_ = nullptr;
    keyValid_ = frameValid_ = false;
}

void RenderSession::reset() {
    keyValid_ = frameValid_ = false;
    error_.clear();
    errorException_ = nullptr;
    setRunning(false);
}

SessionFrame RenderSession::frame(const Scene& s, const Camera& camera, int width, int height) {
    if (!renderer_) throw std::logic_error("RenderSession::frame without a renderer");
    deliverJobProgress();
    FrameKey key;
    key.volume = s.volume ? s.volume->revision() : 0;
    key.embedding = s.embedding ? s.embedding->revision() : 0;
    key.color = s.tf.colorRevision();
    key.material = s.tf.materialRevision();
    key.transition = s.tf.transitionRevision();
    key.settings = s.settings;
    key.camera = camera;
    key.width = width;
    key.height = height;
    const bool changed = !keyValid_ || !(key == lastKey_);
    if (changed) {
        lastKey_ = key;
        keyValid_ = true;
        cancelled_ = false;
    }
    SessionFrame out;
    if (!changed && !(running_ && !cancelled_)) return out;
    const int before = renderCount_;
    renderFrame(s, key);
    out.rendered = renderCount_ != before;
    out.stats = lastStats_;
    return out;
}

void RenderSession::renderFrame(const Scene& s, const FrameKey& key) {
    const bool full = isFullDataMode(key.settings.mode);
    waitingForIndex_ = waitingForField_ = false;
    if (full && s.volume) { // without a volume the render below reports it
        IndexKey index;
        bool known = false;
        try {
            // A search-only edit (ef, nprobe, …) keeps the index: no index stage for it.
            index = {key.volume, pipeline::IndexProvider::identity(key.settings.fullData, *s.volume),
                     key.settings.fullData};
            known = indexKeyValid_ && index == indexKey_;
            // Back to the index in use while a job builds another: that one is not wanted now.
            if (known && indexJob_.valid() && !(indexJobKey_ == index) && indexJobCancel_) *indexJobCancel_ = true;
        } catch (const std::exception& e) {
            fail(e);
            return;
        }
        if (!known) {
            bool ready = false;
            try {
                ready = indexReady(s, index);
            } catch (const std::exception& e) {
                fail(e);
                return;
            }
            waitingForIndex_ = !ready;
            if (!ready) {
                frameValid_ = false;
                setRunning(true);
                return;
            }
            indexKey_ = index;
            indexKeyValid_ = true;
        }
        // The field, or a run that searches: never both at once on the shared index.
        try {
            const bool field = key.settings.fullData.fieldFactor > 0;
            waitingForField_ = field ? !fieldReady(s) : !fieldJobStopped();
        } catch (const std::exception& e) {
            fail(e);
            return;
        }
        if (waitingForField_) {
            frameValid_ = false;
            setRunning(true);
            return;
        }
    } else if (fieldJob_.valid()) {
        *fieldJobCancel_ = true; // other modes search nothing: it may end on its own time
    }
    ++renderAttempts_;
    try {
        FrameStats st;
        if (full) {
            bool done = false;
            st = renderer_->renderStep(s, key.camera, key.width, key.height, &done);
            ++stepCount_;
            report(done ? 1.0 : renderer_->fullData().pipeline().progress(), "positions");
            setRunning(!done && !cancelled_); // a progress callback may have cancelled
        } else {
            frameValid_ = false;
            st = renderer_->render(s, key.camera, key.width, key.height);
            setRunning(false);
        }
        lastStats_ = st;
        frameValid_ = true;
        error_.clear();
        errorException_ = nullptr;
        ++renderCount_;
    } catch (const std::exception& e) {
        // InputError (e.g. a mode this build does not render) or GlError: show it.
        error_ = e.what();
        errorException_ = std::current_exception();
        frameValid_ = false;
        setRunning(false);
    }
}

bool RenderSession::indexReady(const Scene& s, const IndexKey& key) {
    if (indexJob_.valid()) {
        // One job at a time: a job for an older key is cancelled, and its end awaited.
        if (!(indexJobKey_ == key) && indexJobCancel_) *indexJobCancel_ = true;
        if (!finished(indexJob_)) return false;
        std::future<void> done = std::move(indexJob_);
        if (indexJobKey_ == key) {
            done.get(); // its error, if any, is this frame's
            return true;
        }
        discard(done); // a cancelled (or failed) job for an index no longer wanted
    }
    std::shared_ptr<const Volume> volume = s.volume;
    const FullDataParams params = key.params; // what the job is for (the same as the scene's now)
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    indexJobCancel_ = cancel;
    const ann::ProgressFn progress = jobProgress(cancel, "index:");
    report(0.0, "index");
    indexJobKey_ = key;
    indexJob_ = std::async(std::launch::async, [volume, params, progress] {
        pipeline::IndexProvider::shared().get(*volume, params, progress);
    });
    return false;
}

void RenderSession::fail(const std::exception& e) {
    error_ = e.what();
    errorException_ = std::current_exception(); // fail() is called from catch blocks
    frameValid_ = false;
    waitingForIndex_ = waitingForField_ = false;
    setRunning(false);
}

bool RenderSession::fieldJobStopped() {
    if (!fieldJob_.valid()) return true;
    *fieldJobCancel_ = true; // it stops at its next progress report
    if (!finished(fieldJob_)) return false;
    discard(fieldJob_);
    return true;
}

ann::ProgressFn RenderSession::jobProgress(std::shared_ptr<std::atomic<bool>> cancel, std::string prefix) {
    // Called on the job's thread: only stores the report (the destructor cancels and waits for
    // the job; the shared state outlives it anyway). Once cancelled it throws ann::Cancelled.
    return [box = jobProgress_, cancel = std::move(cancel), prefix = std::move(prefix)](double f,
                                                                                       const std::string& stage) {
        if (cancel->load()) throw ann::Cancelled();
        std::lock_guard lock(box->mutex);
        if (box->pending.size() >= JobProgress::kMax) box->pending.erase(box->pending.begin());
        box->pending.emplace_back(f, prefix + stage);
    };
}

void RenderSession::deliverJobProgress() {
    std::vector<std::pair<double, std::string>> reports;
    {
        std::lock_guard lock(jobProgress_->mutex);
        reports.swap(jobProgress_->pending);
    }
    if (!(waitingForIndex_ || waitingForField_)) return; // a job nobody waits for any more
    for (const auto& [f, stage] : reports) report(f, stage);
}

bool RenderSession::fieldReady(const Scene& s) {
    FullDataRenderer& r = renderer_->fullData();
    const pipeline::PositionField::Key want = FullDataRenderer::fieldKey(s); // its index is ready
    if (r.field().valid() && r.field().key() == want) {
        // Rendering from a field searches nothing: a job for another field may end meanwhile.
        if (fieldJob_.valid()) *fieldJobCancel_ = true;
        return true;
    }
    if (fieldJob_.valid() && fieldJobKey_ == want) {
        if (!finished(fieldJob_)) return false;
        auto done = std::move(fieldJob_);
        // Its error, if any, is this frame's; a cancelled build (null) is started again below.
        if (std::shared_ptr<pipeline::PositionField> f = done.get()) {
            r.adoptField(std::move(*f));
            return true;
        }
    } else if (!fieldJobStopped()) {
        return false; // a job for another field: cancelled, its end awaited
    }
    std::shared_ptr<const Volume> volume = s.volume;
    std::shared_ptr<const Embedding> embedding = s.embedding;
    const FullDataParams params = s.settings.fullData;
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    const ann::ProgressFn progress = jobProgress(cancel, std::string());
    report(0.0, "field");
    fieldJobKey_ = want;
    fieldJobCancel_ = cancel;
    fieldJob_ = std::async(std::launch::async, [volume, embedding, params, progress, cancel] {
        auto field = std::make_shared<pipeline::PositionField>();
        try {
            pipeline::SearchResources resources;
            resources.update(*volume, *embedding, params, progress);
            if (field->build(*volume, *embedding, params, params.fieldFactor, resources, progress, cancel.get()))
                return field;
        } catch (const ann::Cancelled&) {
        }
        return std::shared_ptr<pipeline::PositionField>(); // cancelled
    });
    return false;
}

void RenderSession::setRunning(bool on) {
    if (running_ == on) return;
    running_ = on;
    if (runningFn_) runningFn_(on);
}

void RenderSession::report(double fraction, const std::string& stage) {
    if (fraction == progress_ && stage == stage_) return;
    progress_ = fraction;
    stage_ = stage;
    if (progressFn_) progressFn_(fraction, stage);
}

void RenderSession::cancel() {
    if (!running_) return;
    // Between steps (steps run inside frame()): simply take no more. The pipeline's own
    // requestCancel() is for runs on other threads; prepare() clears it.
    cancelled_ = true;
    waitingForIndex_ = false; // a running index job finishes unseen; the next run uses its index
    if (fieldJobCancel_) *fieldJobCancel_ = true; // a field build stops at its next slab
    waitingForField_ = false;
    setRunning(false);
}

} // namespace mvr
