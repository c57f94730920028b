// glad first: Qt's qopengl.h (pulled in by QOpenGLWidget) must not precede it.
#include "render/FullDataRenderer.h"
#include "render/Renderer.h"
#include "render/gl/Framebuffer.h"
#include "render/gl/GlError.h"
#include "render/gl/GlLimits.h"
#include "render/gl/GlLoader.h"
#include "pipeline/RayPlanner.h"

#include "ui/VolumeViewWidget.h"

#include "ui/SceneDocument.h"
#include "ui/ViewOverlayWidget.h"

#include "render/VoxelPick.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QLabel>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QTimer>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>

namespace mvr::ui {

struct VolumeViewWidget::Gl {
    explicit Gl(const gl::GlLimits& limits) : renderer(limits) {}
    Renderer renderer;
    gl::Framebuffer blit; // reads the renderer's float target
    // The last complete-looking image (a finished frame, a full-data run's image once its preview
    // covers the view, or the quick preview after a camera change): shown instead of a run's image
    // while that is still mostly background, so the view never goes black.
    gl::Texture held;
    bool heldValid = false;
    Camera heldCamera;
};

namespace {
// GL work of one event-loop turn: a progressive step is stopped after this (and resumed in the
// next turn), and batches are planned small enough that a step rarely needs stopping.
constexpr double kStepDeadlineMs = 20.0;
constexpr int kInteractiveBudgetMB = 1;
constexpr double kZoomPerNotch = 0.08;

// The quick mode shown right after a camera change in a full-data mode, until the run's own
// image covers the view: the same TF on interpolated positions (or materials).
RenderMode quickModeOf(RenderMode m) { return m == RenderMode::MaterialFull ? RenderMode::MaterialEmbedded : RenderMode::Embedded; }

// Whether a progressive run's image covers the view: every 8×8 tile's corner ray (the first rays
// of RayPlanner's order) has a resolved sample, so PreviewFill gives every pixel a colour.
bool runCoversView(const pipeline::PositionCache& cache) {
    if (!cache.valid()) return true;
    const pipeline::RayPlan& plan = cache.plan();
    const int w = plan.view.width;
    if (w <= 0) return true;
    for (std::size_t r = 0; r < plan.rays.size(); ++r) {
        const int px = plan.rays[r].pixel % w, py = plan.rays[r].pixel / w;
        if (pipeline::RayPlanner::ditherRank(px, py) != 0) continue;
        if (cache.resolved(r) == 0 && !cache.rayComplete(r)) return false;
    }
    return true;
}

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
    busyLabel_ = new QLabel(this);
    busyLabel_->setStyleSheet(QStringLiteral("QLabel { color: #f0f0f0; background: rgba(20, 20, 30, 200); padding: 6px 10px;"
                                             " border-radius: 4px; }"));
    busyLabel_->hide();
    overlayLines_ = new ViewOverlayWidget([this] { return overlaySegments(); }, this);
    overlayLines_->lower(); // under the error and busy labels
    overlayLines_->hide();
    static const QElapsedTimer sinceStart = [] {
        QElapsedTimer t;
        t.start();
        return t;
    }();
    clock_ = [] { return sinceStart.elapsed(); };
    setMouseTracking(true); // the hover read-out
    lastSettings_ = doc_->scene().settings;
    connect(doc_, &SceneDocument::tfChanged, this, qOverload<>(&VolumeViewWidget::update));
    connect(doc_, &SceneDocument::settingsChanged, this, [this] {
        const RenderMode mode = doc_->scene().settings.mode;
        if (mode != lastMode_ && doc_->hasData() && modeMayBeSlow(mode)) {
            // The first frame of another mode may build tables for seconds on the GUI thread: the
            // indicator is painted first (paintGL renders one turn later).
            setBusy(tr("Preparing %1…").arg(QString::fromUtf8(renderModeName(mode).data(),
                                                                qsizetype(renderModeName(mode).size()))));
            busyPending_ = true;
        }
        lastMode_ = mode;
        noteClipChange(lastSettings_, doc_->scene().settings);
        lastSettings_ = doc_->scene().settings;
        refreshOverlay();
        update();
    });
    connect(doc_, &SceneDocument::cameraChanged, this, [this] {
        if (!ownCameraChange_) trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
        refreshOverlay();
        update();
    });
    connect(doc_, &SceneDocument::dataChanged, this, [this] {
        lastMode_ = doc_->scene().settings.mode;
        trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
        refitFramingCamera();
        lastSettings_ = doc_->scene().settings;
        clipOutlines_.clear();
        setHover(QString());
        refreshOverlay();
        update();
    });
    trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
    lastMode_ = doc_->scene().settings.mode;
    session_.onRunningChanged([this](bool on) { emit runningChanged(on); });
    session_.onProgress([this](double f, const std::string& stage) {
        emit progressChanged(f, QString::fromStdString(stage));
    });
}

VolumeViewWidget::~VolumeViewWidget() {
    // The session's destructor stops its index and field jobs (at their next progress report;
    // nothing half-built is kept) and waits, so closing the window leaves no build running.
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
    ++glInitCount_;
    try {
        glGeneration_ = 0;
        ensureGlLoaded();
        const gl::GlLimits limits = gl::GlLimits::query();
        glDescription_ = QString::fromStdString(limits.renderer + ", " + limits.version);
        gl_ = std::make_unique<Gl>(limits);
        session_.attach(&gl_->renderer);
    } catch (const std::exception& e) {
        session_.detach();
        gl_.reset();
        initError_ = tr("OpenGL 4.5 core is not available: %1").arg(QString::fromStdString(e.what()));
    }
}

void VolumeViewWidget::releaseGl() {
    if (!gl_) return;
    // From aboutToBeDestroyed (which does not make the context current) or from our destructor.
    makeCurrent();
    session_.detach();
    try {
        ensureGlLoaded();
        gl_->renderer.releaseGl();
        gl_.reset(); // the blit framebuffer is deleted while the context is current
    } catch (const std::exception&) {
        // Nothing to show any more; the GL objects die with the context anyway.
    }
    gl_.reset();
    doneCurrent();
}

void VolumeViewWidget::resizeGL(int, int) {
    refitFramingCamera();
    update();
}

void VolumeViewWidget::resizeEvent(QResizeEvent* e) {
    QOpenGLWidget::resizeEvent(e);
    overlayLines_->setGeometry(rect());
    overlay_->setMaximumWidth(std::max(100, width() - 24));
    overlay_->move(12, 12);
    overlay_->adjustSize();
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
    QElapsedTimer clock;
    clock.start();
    ++paintCount_;
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, int(width() * dpr)), h = std::max(1, int(height() * dpr));
    QString message = initError_;
    bool queueNext = false, pausedForPopup = false;
    if (gl_) {
        try {
            ensureGlLoaded();
            const GLuint target = defaultFramebufferObject();
            const gl::Texture* show = nullptr;
            if (!doc_->hasData()) {
                message = tr("No data loaded — File ▸ Open scene…, Open data… or New phantom…");
                session_.reset();
                gl_->heldValid = false;
                setBusy(QString());
            } else {
                const Scene& docScene = doc_->scene();
                const Camera camera = docScene.effectiveCamera();
                const RenderMode mode = docScene.settings.mode;
                const bool full = isFullDataMode(mode);
                if (busyPending_) {
                    // The busy indicator is composed with this paint; the slow frame comes next turn.
                    busyPending_ = false;
                    queueNext = true;
                    show = gl_->heldValid ? &gl_->held : nullptr;
                } else {
                    Scene scene = docScene; // shares the data; the batches are planned for interactive steps
                    // The overlay's settings are drawn over the frame (ViewOverlayWidget): no new frame for them.
                    scene.settings.showAxes = scene.settings.showBbox = false;
                    if (full && scene.settings.fullData.fieldFactor == 0) {
                        scene.settings.fullData.memoryBudgetMB =
                            std::min(scene.settings.fullData.memoryBudgetMB, kInteractiveBudgetMB);
                    }
                    const bool heldCurrent = gl_->heldValid && gl_->held.id() != 0 && gl_->held.width() == w && gl_->held.height() == h &&
                                             gl_->heldCamera == camera;
                    if (full && quickPreview_ && !heldCurrent && !heldCoversRun(w, h, camera)) {
                        // A camera (or size) change during or before a run: the quick mode's image
                        // of the new view now, the run's steps from the next turn on.
                        Scene quick = scene;
                        quick.settings.mode = quickModeOf(mode);
                        try {
                            gl_->renderer.render(quick, camera, w, h);
                            keepTarget(w, h, camera);
                        } catch (const std::exception&) {
                            // No quick image (e.g. no embedding volume): the previous one stays.
                        }
                        session_.attach(&gl_->renderer); // the target no longer holds its frame
                        show = gl_->heldValid ? &gl_->held : nullptr;
                        queueNext = true;
                    } else if (full && session_.running() && QApplication::activePopupWidget()) {
                        // A menu (or a combo box's list) is open: it gets the turns, the run waits.
                        show = session_.hasFrame() && runCoversView(gl_->renderer.fullData().pipeline().cache())
                                   ? &gl_->renderer.colorTarget()
                                   : (gl_->heldValid ? &gl_->held : nullptr);
                        pausedForPopup = true;
                    } else {
                        const double progressBefore = session_.progress();
                        deadline_.arm(stepDeadlineMs_, [r = &gl_->renderer] { r->fullData().requestCancel(); });
                        const SessionFrame f = session_.frame(scene, camera, w, h);
                        const bool cut = deadline_.disarm();
                        // A step cut before it got anything done (a loaded machine) gets twice the
                        // time next turn, so a run always advances; back to the bound once it did.
                        if (cut && f.rendered && session_.progress() <= progressBefore)
                            stepDeadlineMs_ = std::min(stepDeadlineMs_ * 2.0, 2000.0);
                        else if (session_.progress() > progressBefore)
                            stepDeadlineMs_ = kStepDeadlineMs;
                        if (f.rendered) emit frameRendered(f.stats.gpuMs);
                        message = QString::fromStdString(session_.error());
                        const bool covers = !full || !session_.running() ||
                                            scene.settings.fullData.fieldFactor > 0 ||
                                            runCoversView(gl_->renderer.fullData().pipeline().cache());
                        if (session_.hasFrame() && covers) {
                            show = &gl_->renderer.colorTarget();
                            if (f.rendered && (!session_.running() || !heldCurrent)) keepTarget(w, h, camera);
                        } else if (gl_->heldValid && session_.error().empty()) {
                            show = &gl_->held;
                        } else if (session_.hasFrame()) {
                            show = &gl_->renderer.colorTarget();
                        }
                        if (f.rendered || !session_.error().empty()) setBusy(QString());
                    }
                }
            }
            glBindFramebuffer(GL_FRAMEBUFFER, target);
            glViewport(0, 0, w, h);
            if (show) {
                gl_->blit.attachColor(0, *show);
                glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->blit.id());
                glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
                glBlitFramebuffer(0, 0, show->width(), show->height(), 0, 0, w, h, GL_COLOR_BUFFER_BIT,
                                  show->width() == w && show->height() == h ? GL_NEAREST : GL_LINEAR);
                glBindFramebuffer(GL_FRAMEBUFFER, target);
                // The frame is composited over the background already; force alpha to 1 so a
                // translucent background cannot make the window compositor blend it again.
                glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
                glClearColor(0.f, 0.f, 0.f, 1.f);
                glClear(GL_COLOR_BUFFER_BIT);
                glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
                ++presentedCount_;
                presentedCamera_ = show == &gl_->held ? gl_->heldCamera : doc_->scene().effectiveCamera();
            } else {
                glClearColor(0.16f, 0.16f, 0.18f, 1.f);
                glClear(GL_COLOR_BUFFER_BIT);
            }
            hasShown_ = show != nullptr;
            glUseProgram(0);
            glBindVertexArray(0);
            blitError_ = false;
        } catch (const std::exception& e) {
            deadline_.disarm();
            message = QString::fromStdString(e.what());
            blitError_ = true;
        }
    }
    showOverlay(message);
    if ((queueNext || session_.wantsFrame()) && !stepQueued_) {
        // Behind the input and timer events that arrived meanwhile (update() from here would
        // be merged into the paint in progress); a job is looked at again every 30 ms.
        stepQueued_ = true;
        QTimer::singleShot(queueNext ? 0 : pausedForPopup ? 50 : session_.pollIntervalMs(), this, [this] {
            stepQueued_ = false;
            update();
        });
    }
    maxPaintMs_ = std::max(maxPaintMs_, double(clock.nsecsElapsed()) / 1e6);
}

void VolumeViewWidget::keepTarget(int w, int h, const Camera& camera) {
    if (gl_->held.id() == 0 || gl_->held.width() != w || gl_->held.height() != h)
        gl_->held = gl::Texture::create2D(GL_RGBA32F, w, h);
    glCopyImageSubData(gl_->renderer.colorTarget().id(), GL_TEXTURE_2D, 0, 0, 0, 0, gl_->held.id(), GL_TEXTURE_2D, 0, 0,
                       0, 0, w, h, 1);
    gl_->heldValid = true;
    gl_->heldCamera = camera;
}

bool VolumeViewWidget::heldCoversRun(int w, int h, const Camera& camera) const {
    // The run's own image is for this view and covers it already: no quick image needed.
    const pipeline::PositionCache& c = gl_->renderer.fullData().pipeline().cache();
    return session_.hasFrame() && c.valid() && c.plan().view.width == w && c.plan().view.height == h &&
           presentedCamera_ == camera && runCoversView(c);
}

bool VolumeViewWidget::modeMayBeSlow(RenderMode m) const {
    // Modes whose first frame builds per-voxel tables (materials, surfaces, the embedding volume);
    // the full-data modes are progressive and show their own progress.
    return m != RenderMode::NN && m != RenderMode::MIP && !isFullDataMode(m);
}

void VolumeViewWidget::setBusy(const QString& text) {
    if (text == busyText_) return;
    busyText_ = text;
    if (text.isEmpty()) {
        busyLabel_->hide();
        if (busyCursor_) {
            unsetCursor();
            busyCursor_ = false;
        }
    } else {
        busyLabel_->setText(text);
        busyLabel_->adjustSize();
        busyLabel_->move(std::max(0, (width() - busyLabel_->width()) / 2), std::max(0, height() - busyLabel_->height() - 12));
        busyLabel_->show();
        busyLabel_->raise();
        setCursor(Qt::BusyCursor);
        busyCursor_ = true;
    }
    emit busyChanged(!text.isEmpty(), text);
}

void VolumeViewWidget::cancelRun() { session_.cancel(); }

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

void VolumeViewWidget::resetCamera() { setViewPreset(ViewPreset::Iso); }

double VolumeViewWidget::aspect() const { return width() > 0 && height() > 0 ? double(width()) / height() : 1.0; }

void VolumeViewWidget::setViewPreset(ViewPreset preset) {
    const Scene& s = doc_->scene();
    if (!s.volume) return;
    std::vector<glm::dvec3> pts = framingPoints(*s.volume);
    if (pts.empty()) pts = framingPoints(s.volume->size());
    Camera c = Camera::fitted(pts, viewPresetAngles(preset), aspect(), 1.0, trackball_.fovYDeg);
    c.nearPlane = trackball_.nearPlane;
    trackball_ = TrackballCamera(c);
    setCameraFromTrackball();
}

void VolumeViewWidget::fitCamera() {
    const Scene& s = doc_->scene();
    if (!s.volume) return;
    std::vector<glm::dvec3> pts = framingPoints(*s.volume);
    if (pts.empty()) pts = framingPoints(s.volume->size());
    trackball_ = TrackballCamera(trackball_.camera().refitted(pts, aspect()));
    setCameraFromTrackball();
}

void VolumeViewWidget::refitFramingCamera() {
    if (!doc_->cameraIsFraming() || !doc_->scene().volume || width() <= 0 || height() <= 0) return;
    try {
        doc_->setFramingCamera(Camera::framing(*doc_->scene().volume, aspect()));
    } catch (const std::exception&) {
        // A degenerate fit (cannot happen for a loaded volume) keeps the camera as it is.
    }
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
    if (e->buttons() == Qt::NoButton) {
        setHover(readoutAt(p));
        return;
    }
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
    // Finer and proportional: a notch (120 units) moves the camera kZoomPerNotch of its distance
    // closer (the trackball's own zoom is linear: 5 notches filled the view of a small volume).
    const double notches = e->angleDelta().y() / 120.0;
    const double d = trackball_.distance();
    const double want = std::max(TrackballCamera::kMinDistance, d * std::pow(1.0 - kZoomPerNotch, notches));
    trackball_.zoom((d - want) / TrackballCamera::kZoomPerUnit);
    setCameraFromTrackball();
    e->accept();
}

void VolumeViewWidget::leaveEvent(QEvent* e) {
    setHover(QString());
    QOpenGLWidget::leaveEvent(e);
}

QString VolumeViewWidget::readoutAt(const QPointF& pos) const {
    if (!doc_->hasData()) return {};
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, int(width() * dpr)), h = std::max(1, int(height() * dpr));
    const int px = int(std::floor(pos.x() * dpr)), py = int(std::floor(pos.y() * dpr));
    const Scene& s = doc_->scene();
    const std::optional<VoxelPick> pick = pickVoxel(s, s.effectiveCamera(), w, h, px, py);
    return pick ? QString::fromStdString(pickText(*pick)) : QString();
}

void VolumeViewWidget::setHover(const QString& text) {
    if (text == hoverText_) return;
    hoverText_ = text;
    if (hoverToolTip_) setToolTip(text);
    emit hoverChanged(text);
}

void VolumeViewWidget::setOverlayClock(std::function<qint64()> nowMs) {
    clock_ = std::move(nowMs);
    refreshOverlay();
}

void VolumeViewWidget::noteClipChange(const RenderSettings& before, const RenderSettings& after) {
    const std::vector<ClipFace> moved = changedClipFaces(before, after);
    if (moved.empty()) return;
    const qint64 until = clock_() + kClipOutlineMs;
    for (const ClipFace& f : moved) {
        auto it = std::find_if(clipOutlines_.begin(), clipOutlines_.end(), [&](const ClipOutline& o) { return o.face == f; });
        if (it != clipOutlines_.end())
            it->untilMs = until;
        else
            clipOutlines_.push_back({f, until});
    }
    // Repaint once the outline is due to go (a little after, so the clock has passed it).
    QTimer::singleShot(int(kClipOutlineMs) + 20, this, [this] { refreshOverlay(); });
}

void VolumeViewWidget::refreshOverlay() {
    const bool any = !overlaySegments().empty();
    if (any != overlayLines_->isVisible()) overlayLines_->setVisible(any);
    if (any) overlayLines_->update();
}

std::vector<ClipFace> VolumeViewWidget::activeClipFaces() const {
    const qint64 now = clock_();
    std::vector<ClipFace> out;
    for (const ClipOutline& o : clipOutlines_)
        if (now < o.untilMs) out.push_back(o.face);
    return out;
}

std::vector<OverlaySegment> VolumeViewWidget::overlaySegments() const {
    const Scene& s = doc_->scene();
    if (!doc_->hasData() || !s.volume) return {};
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, int(width() * dpr)), h = std::max(1, int(height() * dpr));
    return viewOverlaySegments(s.effectiveCamera(), s.volume->size(), s.settings, activeClipFaces(), w, h);
}

} // namespace mvr::ui
