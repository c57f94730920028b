#pragma once
// The volume view (QOpenGLWidget): hosts the one shared mvr::Renderer, renders the document's
// scene into the renderer's float target and blits it to the widget. Renders only when what it
// shows changed (TF, settings, camera, data, size). Trackball camera (docs/decisions.md K1): left drag
// rotates, right drag pans, the wheel zooms; every change is written to the scene's camera.
// Errors (a mode this build cannot render, missing data, GL failures) are shown as overlay text.
//
// The full-data modes render progressively: one Renderer::renderStep (one batch of rays) per
// paint, and the next paint is queued behind the events that arrived meanwhile, so the window
// stays responsive. The run's state goes out through signals (runningChanged, progressChanged);
// the host shows it (mvr-studio: FullDataProgressWidget in the status bar) and may cancelRun().
// A cancelled run keeps its partial image; the next change of anything the frame depends on
// starts a new run (camera, size, data, parameters) or resumes the cached one (TF, mode).
//
// Include this header after any glad/render header in one translation unit: Qt's qopengl.h must
// not come before glad's gl.h.
#include "ann/ProgressReporter.h"
#include "core/Camera.h"
#include "core/RenderSettings.h"
#include "core/Revision.h"
#include "pipeline/PipelineStats.h"
#include "pipeline/PositionField.h"

#include <QOpenGLWidget>
#include <QPointF>
#include <QString>

#include <atomic>
#include <exception>
#include <future>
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
    int renderCount() const { return renderCount_; }
    // Render attempts, failed ones (errors) included.
    int renderAttempts() const { return renderAttempts_; }
    // How often GL was (re)initialised: once per context Qt gave the widget.
    int glInitCount() const { return glInitCount_; }
    bool hasFrame() const { return frameValid_; }
    // Empty when the last frame rendered.
    QString errorText() const { return error_; }
    // The GL_RENDERER / GL_VERSION of the widget's context, once initialised.
    QString glDescription() const { return glDescription_; }
    const TrackballCamera& trackball() const { return trackball_; }

    // Progressive full-data runs: true while steps are left (not after done, cancel or an error).
    bool isRunning() const { return running_; }
    // Whether a full-data run waits for its neighbour index (built or loaded on a worker thread).
    bool isObtainingIndex() const { return waitingForIndex_; }
    // Whether the view waits for its position field (field_factor > 0; built on a worker thread).
    bool isBuildingField() const { return waitingForField_; }
    // Renderer steps taken in full-data modes (each is also counted by renderCount()).
    int stepCount() const { return stepCount_; }
    // The last reported fraction (0 … 1) and stage (see progressChanged).
    double progress() const { return progress_; }
    QString stage() const { return stage_; }
    // What the current full-data run did (neighbour searches, batches, …); zero before one.
    pipeline::PipelineStats fullDataStats() const;

public slots:
    // Trackball reset (volume centre, distance 2·W), written to the scene.
    void resetCamera();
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
    struct Gl;        // renderer + blit framebuffer; keeps glad out of this header
    struct FrameKey { // everything a frame depends on
        Revision volume = 0, embedding = 0, color = 0, material = 0, transition = 0;
        RenderSettings settings;
        Camera camera;
        int width = 0, height = 0;
        bool operator==(const FrameKey&) const = default;
    };
    struct IndexKey { // what a new neighbour index (built inside one step, for seconds) depends on
        Revision volume = 0;
        std::string index;     // pipeline::IndexProvider::identity: backend and build parameters
        FullDataParams params; // what a job for it is started with (search-only fields do not count)
        bool operator==(const IndexKey& o) const { return volume == o.volume && index == o.index; }
    };

    void releaseGl(); // context about to go: drop every GL resource
    void ensureGlLoaded();
    FrameKey currentKey(int w, int h) const;
    void setCameraFromTrackball();
    void showOverlay(const QString& text);
    // One frame of `key`: render(), or in full-data modes one step — deferred by one frame when
    // the step may build a neighbour index, so the host can show that stage first.
    void renderFrame(const FrameKey& key, int w, int h);
    // Starts the index job for `key` if needed; true once its index is there (rethrows its error).
    bool indexReady(const IndexKey& key);
    // The same for the position field of the scene's settings (after its index is ready): starts
    // the field job if needed; true once the renderer has the field.
    bool fieldReady();
    // Stops a field job no frame needs any more; true once none runs (its searches must not
    // overlap the renderer's own on the shared index).
    bool fieldJobStopped();
    // The progress callback of a worker job: reported (with `prefix`) while `*waiting`; throws
    // ann::Cancelled once `cancel` is set.
    ann::ProgressFn jobProgress(std::shared_ptr<std::atomic<bool>> cancel, QString prefix, bool VolumeViewWidget::*waiting);
    void setRunning(bool on);
    void failFrame(const std::exception& e); // shows the error, stops the run and any waiting
    void reportProgress(double fraction, const QString& stage);

    SceneDocument* doc_;
    std::unique_ptr<Gl> gl_;
    std::uint64_t glGeneration_ = 0;
    QString glDescription_;
    QString initError_;
    TrackballCamera trackball_;
    bool ownCameraChange_ = false;
    QPointF lastPos_;
    FrameKey lastKey_;
    bool keyValid_ = false;
    bool frameValid_ = false;
    int renderCount_ = 0;
    int renderAttempts_ = 0;
    int glInitCount_ = 0;
    QString error_;
    QLabel* overlay_ = nullptr;

    // Progressive full-data state.
    bool running_ = false;
    bool cancelled_ = false;    // by the user, until the next change
    bool stepQueued_ = false;   // the next paint is posted
    IndexKey indexKey_;         // of the last step
    bool indexKeyValid_ = false;
    // The neighbour index for a new key is obtained on a worker thread (pipeline::IndexProvider,
    // which the renderer shares), so a build of seconds neither blocks the window nor freezes the
    // progress bar; the run's first step then finds it in memory.
    std::future<void> indexJob_;
    IndexKey indexJobKey_;
    // Set to stop the job at its next progress report (ann::Cancelled): when the view closes, or
    // when it no longer needs that index.
    std::shared_ptr<std::atomic<bool>> indexJobCancel_;
    bool waitingForIndex_ = false;
    // The position field (FullDataParams::fieldFactor) is built on a worker thread too (16 M
    // samples at s = 4 on a 64³ volume: a minute), cancellable, then adopted by the renderer.
    std::future<std::shared_ptr<pipeline::PositionField>> fieldJob_;
    pipeline::PositionField::Key fieldJobKey_;
    std::shared_ptr<std::atomic<bool>> fieldJobCancel_;
    bool waitingForField_ = false;
    int stepCount_ = 0;
    double progress_ = 0.0;
    QString stage_;
};

} // namespace mvr::ui
