// glad first: Qt's qopengl.h (pulled in by QOpenGLWidget) must not precede it.
#include "render/FullDataRenderer.h"
#include "render/Renderer.h"
#include "render/gl/Framebuffer.h"
#include "render/gl/GlError.h"
#include "render/gl/GlLimits.h"
#include "render/gl/GlLoader.h"

#include "ui/VolumeViewWidget.h"

#include "ui/SceneDocument.h"

#include <QLabel>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QTimer>
#include <QWheelEvent>

#include "ann/ProgressReporter.h"
#include "pipeline/SearchResources.h"

#include <algorithm>
#include <chrono>
#include <exception>

namespace mvr::ui {

struct VolumeViewWidget::Gl {
    explicit Gl(const gl::GlLimits& limits) : renderer(limits) {}
    Renderer renderer;
    gl::Framebuffer blit; // reads the renderer's float target
};

namespace {
QSurfaceFormat coreFormat() {
    QSurfaceFormat f;
    f.setRenderableType(QSurfaceFormat::OpenGL);
    f.setVersion(4, 5);
    f.setProfile(QSurfaceFormat::CoreProfile);
    f.setDepthBufferSize(0);
    f.setStencilBufferSize(0);
    f.setSamples(0);
    return f;
}

gl::GlProc qtProc(void* user, const char* name) {
    return reinterpret_cast<gl::GlProc>(static_cast<QOpenGLContext*>(user)->getProcAddress(name));
}
} // namespace

void VolumeViewWidget::setDefaultSurfaceFormat() { QSurfaceFormat::setDefaultFormat(coreFormat()); }

namespace {
// A finished job whose result nobody wants any more: collect it, errors (a cancel) included.
template <class T> void discard(std::future<T>& job) {
    try {
        job.get();
    } catch (const std::exception&) {
    }
}
} // namespace

VolumeViewWidget::VolumeViewWidget(SceneDocument* doc, QWidget* parent) : QOpenGLWidget(parent), doc_(doc) {
    setFormat(coreFormat());
    setMinimumSize(200, 200);
    setFocusPolicy(Qt::StrongFocus);
    overlay_ = new QLabel(this);
    overlay_->setWordWrap(true);
    overlay_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    overlay_->setStyleSheet(QStringLiteral("QLabel { color: #ffe0e0; background: rgba(40, 0, 0, 190); padding: 8px;"
                                           " border-radius: 4px; }"));
    overlay_->hide();
    connect(doc_, &SceneDocument::tfChanged, this, qOverload<>(&VolumeViewWidget::update));
    connect(doc_, &SceneDocument::settingsChanged, this, qOverload<>(&VolumeViewWidget::update));
    connect(doc_, &SceneDocument::cameraChanged, this, [this] {
        if (!ownCameraChange_) trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
        update();
    });
    connect(doc_, &SceneDocument::dataChanged, this, [this] {
        trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
        update();
    });
    trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
}

VolumeViewWidget::~VolumeViewWidget() {
    // An index job reports to this object: stop it (at its next progress report, ann::Cancelled;
    // nothing half-built is kept) and wait for that, so closing the window does not leave a
    // build running for minutes.
    if (indexJobCancel_) *indexJobCancel_ = true;
    if (fieldJobCancel_) *fieldJobCancel_ = true;
    if (indexJob_.valid()) indexJob_.wait();
    if (fieldJob_.valid()) fieldJob_.wait();
    // QOpenGLWidget's destructor destroys the context (emitting aboutToBeDestroyed) after this
    // part of the object is gone: release now and cut the connection.
    if (context()) {
        disconnect(context(), nullptr, this, nullptr);
        releaseGl();
    }
}

void VolumeViewWidget::ensureGlLoaded() {
    // glad's pointers are process-wide; a headless context (tests, thumbnails) may have loaded
    // its own since our last frame.
    if (glGeneration_ != 0 && glGeneration_ == gl::glLoadGeneration()) return;
    gl::loadGl(&qtProc, context());
    glGeneration_ = gl::glLoadGeneration();
}

void VolumeViewWidget::initializeGL() {
    // Qt replaces the context when the widget moves to another top-level window (docking,
    // undocking): every resource is re-created here, and dropped when the old context goes.
    connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &VolumeViewWidget::releaseGl, Qt::DirectConnection);
    initError_.clear();
    keyValid_ = frameValid_ = false;
    ++glInitCount_;
    try {
        glGeneration_ = 0;
        ensureGlLoaded();
        const gl::GlLimits limits = gl::GlLimits::query();
        glDescription_ = QString::fromStdString(limits.renderer + ", " + limits.version);
        gl_ = std::make_unique<Gl>(limits);
        gl_->renderer.fullData().setProgress([this](double fraction, const std::string& stage) {
            reportProgress(fraction, QString::fromStdString(stage));
        });
    } catch (const std::exception& e) {
        gl_.reset();
        initError_ = tr("OpenGL 4.5 core is not available: %1").arg(QString::fromStdString(e.what()));
    }
}

void VolumeViewWidget::releaseGl() {
    if (!gl_) return;
    // From aboutToBeDestroyed (which does not make the context current) or from our destructor.
    makeCurrent();
    try {
        ensureGlLoaded();
        gl_->renderer.releaseGl();
        gl_.reset(); // the blit framebuffer is deleted while the context is current
    } catch (const std::exception&) {
        // Nothing to show any more; the GL objects die with the context anyway.
    }
    gl_.reset();
    doneCurrent();
    keyValid_ = frameValid_ = false;
}

void VolumeViewWidget::resizeGL(int, int) { update(); }

void VolumeViewWidget::resizeEvent(QResizeEvent* e) {
    QOpenGLWidget::resizeEvent(e);
    overlay_->setMaximumWidth(std::max(100, width() - 24));
    overlay_->move(12, 12);
    overlay_->adjustSize();
}

VolumeViewWidget::FrameKey VolumeViewWidget::currentKey(int w, int h) const {
    const Scene& s = doc_->scene();
    FrameKey k;
    k.volume = s.volume ? s.volume->revision() : 0;
    k.embedding = s.embedding ? s.embedding->revision() : 0;
    k.color = s.tf.colorRevision();
    k.material = s.tf.materialRevision();
    k.transition = s.tf.transitionRevision();
    k.settings = s.settings;
    k.camera = s.effectiveCamera();
    k.width = w;
    k.height = h;
    return k;
}

void VolumeViewWidget::showOverlay(const QString& text) {
    if (text.isEmpty()) {
        overlay_->hide();
        return;
    }
    overlay_->setText(text);
    overlay_->adjustSize();
    overlay_->show();
}

void VolumeViewWidget::paintGL() {
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, int(width() * dpr)), h = std::max(1, int(height() * dpr));
    QString message = initError_;
    bool blit = false;
    if (gl_) {
        try {
            ensureGlLoaded();
            if (!doc_->hasData()) {
                message = tr("No data loaded — File ▸ Open scene…, Open data… or New phantom…");
                keyValid_ = frameValid_ = false;
                error_.clear();
                setRunning(false);
            } else {
                const FrameKey key = currentKey(w, h);
                const bool changed = !keyValid_ || !(key == lastKey_);
                if (changed) {
                    lastKey_ = key;
                    keyValid_ = true;
                    cancelled_ = false;
                }
                if (changed || (running_ && !cancelled_)) renderFrame(key, w, h);
                message = error_;
                blit = frameValid_;
            }
            const GLuint target = defaultFramebufferObject();
            glBindFramebuffer(GL_FRAMEBUFFER, target);
            glViewport(0, 0, w, h);
            if (blit) {
                gl_->blit.attachColor(0, gl_->renderer.colorTarget());
                glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->blit.id());
                glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
                glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
                glBindFramebuffer(GL_FRAMEBUFFER, target);
                // The frame is composited over the background already; force alpha to 1 so a
                // translucent background cannot make the window compositor blend it again.
                glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
                glClearColor(0.f, 0.f, 0.f, 1.f);
                glClear(GL_COLOR_BUFFER_BIT);
                glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
            } else {
                glClearColor(0.16f, 0.16f, 0.18f, 1.f);
                glClear(GL_COLOR_BUFFER_BIT);
            }
            glUseProgram(0);
            glBindVertexArray(0);
        } catch (const std::exception& e) {
            message = QString::fromStdString(e.what());
            frameValid_ = false;
        }
    }
    showOverlay(message);
    if (running_ && !cancelled_ && !stepQueued_) {
        // Behind the input and timer events that arrived meanwhile (update() from here would
        // be merged into the paint in progress).
        stepQueued_ = true;
        // While the index job runs, look again every 30 ms rather than spin.
        QTimer::singleShot(waitingForIndex_ || waitingForField_ ? 30 : 0, this, [this] {
            stepQueued_ = false;
            update();
        });
    }
}

void VolumeViewWidget::renderFrame(const FrameKey& key, int w, int h) {
    const bool full = isFullDataMode(key.settings.mode);
    waitingForIndex_ = waitingForField_ = false;
    if (full && doc_->scene().volume) { // without a volume the render below reports it
        IndexKey index;
        bool known = false;
        try {
            // A search-only edit (ef, nprobe, …) keeps the index: no index stage for it.
            index = {key.volume, pipeline::IndexProvider::identity(key.settings.fullData, *doc_->scene().volume),
                     key.settings.fullData};
            known = indexKeyValid_ && index == indexKey_;
            // Back to the index in use while a job builds another: that one is not wanted now.
            if (known && indexJob_.valid() && !(indexJobKey_ == index) && indexJobCancel_) *indexJobCancel_ = true;
        } catch (const std::exception& e) {
            failFrame(e);
            return;
        }
        if (!known) {
            bool ready = false;
            try {
                ready = indexReady(index);
            } catch (const std::exception& e) {
                failFrame(e);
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
            waitingForField_ = field ? !fieldReady() : !fieldJobStopped();
        } catch (const std::exception& e) {
            failFrame(e);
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
        const Scene& s = doc_->scene();
        FrameStats st;
        if (full) {
            bool done = false;
            st = gl_->renderer.renderStep(s, key.camera, w, h, &done);
            ++stepCount_;
            reportProgress(done ? 1.0 : gl_->renderer.fullData().pipeline().progress(), QStringLiteral("positions"));
            setRunning(!done && !cancelled_); // a progress slot may have cancelled
        } else {
            frameValid_ = false;
            st = gl_->renderer.render(s, key.camera, w, h);
            setRunning(false);
        }
        frameValid_ = true;
        error_.clear();
        ++renderCount_;
        emit frameRendered(st.gpuMs);
    } catch (const std::exception& e) {
        // InputError (e.g. a mode this build does not render) or GlError: show it.
        error_ = QString::fromStdString(e.what());
        frameValid_ = false;
        setRunning(false);
    }
}

bool VolumeViewWidget::indexReady(const IndexKey& key) {
    if (indexJob_.valid()) {
        // One job at a time: a job for an older key is cancelled, and its end awaited.
        if (!(indexJobKey_ == key) && indexJobCancel_) *indexJobCancel_ = true;
        if (indexJob_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
        std::future<void> done = std::move(indexJob_);
        if (indexJobKey_ == key) {
            done.get(); // its error, if any, is this frame's
            return true;
        }
        discard(done); // a cancelled (or failed) job for an index no longer wanted
    }
    const Scene& s = doc_->scene();
    std::shared_ptr<const Volume> volume = s.volume;
    const FullDataParams params = key.params; // what the job is for (the same as the scene's now)
    // Called on the job's thread: queued to the GUI thread (the destructor waits for the job, so
    // `this` outlives every call; events still queued for a destroyed widget are dropped).
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    indexJobCancel_ = cancel;
    const ann::ProgressFn progress = jobProgress(cancel, QStringLiteral("index:"), &VolumeViewWidget::waitingForIndex_);
    reportProgress(0.0, QStringLiteral("index"));
    indexJobKey_ = key;
    indexJob_ = std::async(std::launch::async, [volume, params, progress] {
        pipeline::IndexProvider::shared().get(*volume, params, progress);
    });
    return false;
}

void VolumeViewWidget::failFrame(const std::exception& e) {
    error_ = QString::fromStdString(e.what());
    frameValid_ = false;
    waitingForIndex_ = waitingForField_ = false;
    setRunning(false);
}

bool VolumeViewWidget::fieldJobStopped() {
    if (!fieldJob_.valid()) return true;
    *fieldJobCancel_ = true; // it stops at its next progress report
    if (fieldJob_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
    discard(fieldJob_);
    return true;
}

ann::ProgressFn VolumeViewWidget::jobProgress(std::shared_ptr<std::atomic<bool>> cancel, QString prefix,
                                              bool VolumeViewWidget::*waiting) {
    // Called on the job's thread: queued to the GUI thread (the destructor cancels and waits for
    // the job, so `this` outlives every call; events still queued for a destroyed widget are
    // dropped). Once cancelled it throws ann::Cancelled before touching `this`.
    return [this, cancel = std::move(cancel), prefix = std::move(prefix), waiting](double f, const std::string& stage) {
        if (cancel->load()) throw ann::Cancelled();
        const QString st = prefix + QString::fromStdString(stage);
        QMetaObject::invokeMethod(this, [this, f, st, waiting] {
            if (this->*waiting) reportProgress(f, st);
        }, Qt::QueuedConnection);
    };
}

bool VolumeViewWidget::fieldReady() {
    const Scene& s = doc_->scene();
    FullDataRenderer& r = gl_->renderer.fullData();
    const pipeline::PositionField::Key want = FullDataRenderer::fieldKey(s); // its index is ready
    if (r.field().valid() && r.field().key() == want) {
        // Rendering from a field searches nothing: a job for another field may end meanwhile.
        if (fieldJob_.valid()) *fieldJobCancel_ = true;
        return true;
    }
    if (fieldJob_.valid() && fieldJobKey_ == want) {
        if (fieldJob_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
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
    const ann::ProgressFn progress = jobProgress(cancel, QString(), &VolumeViewWidget::waitingForField_);
    reportProgress(0.0, QStringLiteral("field"));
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

void VolumeViewWidget::setRunning(bool on) {
    if (running_ == on) return;
    running_ = on;
    emit runningChanged(on);
}

void VolumeViewWidget::reportProgress(double fraction, const QString& stage) {
    if (fraction == progress_ && stage == stage_) return;
    progress_ = fraction;
    stage_ = stage;
    emit progressChanged(fraction, stage);
}

void VolumeViewWidget::cancelRun() {
    if (!running_) return;
    // Between steps (this runs on the GUI thread, steps run in paintGL): simply take no more.
    // The pipeline's own requestCancel() is for runs on other threads; prepare() clears it.
    cancelled_ = true;
    waitingForIndex_ = false; // a running index job finishes unseen; the next run uses its index
    if (fieldJobCancel_) *fieldJobCancel_ = true; // a field build stops at its next slab
    waitingForField_ = false;
    setRunning(false);
}

pipeline::PipelineStats VolumeViewWidget::fullDataStats() const {
    return gl_ ? gl_->renderer.fullData().pipeline().stats() : pipeline::PipelineStats{};
}

void VolumeViewWidget::setCameraFromTrackball() {
    ownCameraChange_ = true;
    try {
        doc_->setCamera(trackball_.camera());
    } catch (const std::exception&) {
        // A degenerate camera (cannot happen with the trackball's own state) is simply not applied.
    }
    ownCameraChange_ = false;
}

void VolumeViewWidget::resetCamera() {
    const Scene& s = doc_->scene();
    if (!s.volume) return;
    trackball_.reset(s.volume->size());
    setCameraFromTrackball();
}

void VolumeViewWidget::mousePressEvent(QMouseEvent* e) {
    lastPos_ = e->position();
    e->accept();
}

void VolumeViewWidget::mouseMoveEvent(QMouseEvent* e) {
    const QPointF p = e->position();
    const double dx = p.x() - lastPos_.x(), dy = p.y() - lastPos_.y();
    lastPos_ = p;
    if (!doc_->hasData()) return;
    // Only exactly-left or exactly-right drags navigate (docs/decisions.md K1).
    if (e->buttons() == Qt::LeftButton)
        trackball_.rotate(dx, dy);
    else if (e->buttons() == Qt::RightButton)
        trackball_.pan(dx, dy, width(), height());
    else
        return;
    setCameraFromTrackball();
}

void VolumeViewWidget::mouseReleaseEvent(QMouseEvent* e) { e->accept(); }

void VolumeViewWidget::wheelEvent(QWheelEvent* e) {
    if (!doc_->hasData()) return;
    trackball_.zoom(e->angleDelta().y());
    setCameraFromTrackball();
    e->accept();
}

} // namespace mvr::ui
