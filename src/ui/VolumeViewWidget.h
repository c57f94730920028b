#pragma once
// The volume view (QOpenGLWidget): hosts the one shared mvr::Renderer, renders the document's
// scene into the renderer's float target and blits it to the widget. Renders only when what it
// shows changed (TF, settings, camera, data, size). Trackball camera (docs/decisions.md K1): left drag
// rotates, right drag pans, the wheel zooms; every change is written to the scene's camera.
// Errors (a mode this build cannot render, missing data, GL failures) are shown as overlay text.
//
// What to draw when, and the full-data modes' background work, belong to a RenderSession (Qt-free,
// src/render/RenderSession.h): this widget calls its frame() from paintGL and forwards its
// callbacks as signals. The full-data modes render progressively: one step (one batch of rays) per
// paint, and the next paint is queued behind the events that arrived meanwhile, so the window
// stays responsive. The run's state goes out through signals (runningChanged, progressChanged);
// the host shows it (mvr-studio: FullDataProgressWidget in the status bar) and may cancelRun().
// A cancelled run keeps its partial image; the next change of anything the frame depends on
// starts a new run (camera, size, data, parameters) or resumes the cached one (TF, mode).
//
// Include this header after any glad/render header in one translation unit: Qt's qopengl.h must
// not come before glad's gl.h.
#include "core/Camera.h"
#include "pipeline/PipelineStats.h"
#include "render/RenderSession.h"

#include <QOpenGLWidget>
#include <QPointF>
#include <QString>

#include <memory>

class QLabel;

namespace mvr::ui {

class SceneDocument;

class VolumeViewWidget : public QOpenGLWidget {
    Q_OBJECT
public:
    explicit VolumeViewWidget(SceneDocument* doc, QWidget* parent = nullptr);
    ~VolumeViewWidget() override;

    // OpenGL 4.5 core, no depth/stencil: call before constructing the QApplication (Qt shares
    // the default format between the widget and the window that composes it).
    static void setDefaultSurfaceFormat();

    // Frames actually rendered (not just re-blitted): tests check the render-on-change rule.
    int renderCount() const { return session_.renderCount(); }
    // Render attempts, failed ones (errors) included.
    int renderAttempts() const { return session_.renderAttempts(); }
    // How often GL was (re)initialised: once per context Qt gave the widget.
    int glInitCount() const { return glInitCount_; }
    bool hasFrame() const { return session_.hasFrame() && !blitError_; }
    // Empty when the last frame rendered.
    QString errorText() const { return QString::fromStdString(session_.error()); }
    // The GL_RENDERER / GL_VERSION of the widget's context, once initialised.
    QString glDescription() const { return glDescription_; }
    const TrackballCamera& trackball() const { return trackball_; }

    // Progressive full-data runs: true while steps are left (not after done, cancel or an error).
    bool isRunning() const { return session_.running(); }
    // Whether a full-data run waits for its neighbour index (built or loaded on a worker thread).
    bool isObtainingIndex() const { return session_.waitingForIndex(); }
    // Whether the view waits for its position field (field_factor > 0; built on a worker thread).
    bool isBuildingField() const { return session_.waitingForField(); }
    // Renderer steps taken in full-data modes (each is also counted by renderCount()).
    int stepCount() const { return session_.stepCount(); }
    // The last reported fraction (0 … 1) and stage (see progressChanged).
    double progress() const { return session_.progress(); }
    QString stage() const { return QString::fromStdString(session_.stage()); }
    // What the current full-data run did (neighbour searches, batches, …); zero before one.
    pipeline::PipelineStats fullDataStats() const;

public slots:
    // The default view (Camera::framing: three-quarter view fitted to the drawn voxels for this
    // view's aspect), written to the scene.
    void resetCamera();
    // A named view (Camera.h ViewPreset) fitted like resetCamera; fitCamera keeps the direction.
    void setViewPreset(mvr::ViewPreset preset);
    void fitCamera();
    // Stops the progressive run after the step in progress; the partial image stays shown.
    void cancelRun();

signals:
    void frameRendered(double gpuMs);
    void runningChanged(bool running);
    // `stage` is the pipeline's: "index:<stage>" while the neighbour index is obtained (`fraction`
    // of that stage; "index" before it starts), then "positions" (`fraction` of the run's planned
    // samples done, non-decreasing within a run, 1 when the image is final).
    void progressChanged(double fraction, const QString& stage);

protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;

private:
    struct Gl; // renderer + blit framebuffer; keeps glad out of this header

    void releaseGl(); // context about to go: drop every GL resource
    void ensureGlLoaded();
    void setCameraFromTrackball();
    double aspect() const;
    void refitFramingCamera(); // while the document's camera is its default framing
    void showOverlay(const QString& text);

    SceneDocument* doc_;
    RenderSession session_; // declared before gl_: detached from the renderer before it goes
    std::unique_ptr<Gl> gl_;
    std::uint64_t glGeneration_ = 0;
    QString glDescription_;
    QString initError_;
    TrackballCamera trackball_;
    bool ownCameraChange_ = false;
    QPointF lastPos_;
    int glInitCount_ = 0;
    bool blitError_ = false; // the last paint failed after the frame (shown as an error)
    bool stepQueued_ = false; // the next paint is posted
    QLabel* overlay_ = nullptr;
};

} // namespace mvr::ui
