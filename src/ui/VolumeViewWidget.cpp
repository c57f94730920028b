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

#include <algorithm>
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
        refitFramingCamera();
        update();
    });
    trackball_ = TrackballCamera(doc_->scene().effectiveCamera());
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
    const double dpr = devicePixelRatioF();
    const int w = std::max(1, int(width() * dpr)), h = std::max(1, int(height() * dpr));
    QString message = initError_;
    bool blit = false;
    if (gl_) {
        try {
            ensureGlLoaded();
            if (!doc_->hasData()) {
                message = tr("No data loaded — File ▸ Open scene…, Open data… or New phantom…");
                session_.reset();
            } else {
                const SessionFrame f = session_.frame(doc_->scene(), doc_->scene().effectiveCamera(), w, h);
                if (f.rendered) emit frameRendered(f.stats.gpuMs);
                message = QString::fromStdString(session_.error());
                blit = session_.hasFrame();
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
            blitError_ = false;
        } catch (const std::exception& e) {
            message = QString::fromStdString(e.what());
            blitError_ = true;
        }
    }
    showOverlay(message);
    if (session_.wantsFrame() && !stepQueued_) {
        // Behind the input and timer events that arrived meanwhile (update() from here would
        // be merged into the paint in progress); a job is looked at again every 30 ms.
        stepQueued_ = true;
        QTimer::singleShot(session_.pollIntervalMs(), this, [this] {
            stepQueued_ = false;
            update();
        });
    }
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
