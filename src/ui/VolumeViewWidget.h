#pragma once
// The volume view (QOpenGLWidget): hosts the one shared mvr::Renderer, renders the document's
// scene into the renderer's float target and blits it to the widget. Renders only when what it
// shows changed (TF, settings, camera, data, size). Trackball camera (docs/decisions.md K1): left drag
// rotates, right drag pans, the wheel zooms; every change is written to the scene's camera.
// Errors (a mode this build cannot render, missing data, GL failures) are shown as overlay text.
//
// What to draw when, and the full-data modes' background work, belong to a RenderSession (Qt-free,
// src/render/RenderSession.h): this widget calls its frame() from paintGL and forwards its
// callbacks as signals. The full-data modes render progressively: one step per paint, planned in
// 1 MB batches and stopped after 20 ms (StepDeadline; resumed next turn), the next paint queued
// behind the events that arrived meanwhile and held back while a menu is open, so the window stays
// responsive. The last complete image is shown until a run's preview covers the view (never the
// empty view while the index or field is built); a camera change shows the quick mode's image of
// the new view in the very next paint. A mode whose first frame builds tables shows a busy
// indicator, painted before that frame. The run's state goes out through signals (runningChanged, progressChanged);
// the host shows it (mvr-studio: FullDataProgressWidget in the status bar) and may cancelRun().
// A cancelled run keeps its partial image; the next change of anything the frame depends on
// starts a new run (camera, size, data, parameters) or resumes the cached one (TF, mode).
//
// Over the frame (ViewOverlayWidget, render/ViewOverlay.h): the orientation triad (show_axes), the
// volume's box (show_bbox), and for kClipOutlineMs after a clip_min/clip_max change the outline
// of each clip plane that moved. Hovering reports the voxel under the mouse (render/VoxelPick.h)
// through hoverChanged / hoverText() (mvr-studio: the status bar; the ManiVault view: a tooltip).
//
// Include this header after any glad/render header in one translation unit: Qt's qopengl.h must
// not come before glad's gl.h.
#include "core/Camera.h"
#include "core/RenderSettings.h"
#include "pipeline/PipelineStats.h"
#include "render/RenderSession.h"
#include "render/ViewOverlay.h"
#include "ui/StepDeadline.h"

#include <QOpenGLWidget>
#include <QPointF>
#include <QString>

#include <functional>
#include <memory>
#include <vector>

class QLabel;

namespace mvr::ui {

class SceneDocument;
class ViewOverlayWidget;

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
    // The longest paintGL (ms) since the last resetPaintStats(): the GL work of one event-loop turn.
    double maxPaintMs() const { return maxPaintMs_; }
    void resetPaintStats() { maxPaintMs_ = 0.0; }
    // Paints that showed an image, and the camera of the image shown last.
    int presentedCount() const { return presentedCount_; }
    const Camera& presentedCamera() const { return presentedCamera_; }
    int paintCount() const { return paintCount_; }
    // Whether the last paint showed an image (not the empty view).
    bool hasShownImage() const { return hasShown_; }
    // The busy indicator ("Preparing material-mc…"): shown, and painted, before the first frame of
    // a mode that builds tables; gone with that frame. Empty when not busy.
    QString busyText() const { return busyText_; }
    // In full-data modes a camera change first shows the quick mode's image (`embedded`, or
    // `material-embedded` for material-full) of the new view, then the run (default on).
    void setQuickPreview(bool on) { quickPreview_ = on; }

    // How long a moved clip plane's outline stays after the last clip change.
    static constexpr qint64 kClipOutlineMs = 1000;
    // The clock of the clip outlines (ms, monotonic); tests replace it to step time exactly.
    void setOverlayClock(std::function<qint64()> nowMs);
    // The clip faces whose outline is drawn now.
    std::vector<ClipFace> activeClipFaces() const;
    // The overlay's lines now, in device pixels of the frame (what ViewOverlayWidget paints).
    std::vector<OverlaySegment> overlaySegments() const;
    // The read-out of the voxel under the mouse (VoxelPick.h pickText), empty when the mouse is
    // outside the view or its pixel shows no voxel. readoutAt: the same for any point (logical px).
    QString hoverText() const { return hoverText_; }
    QString readoutAt(const QPointF& pos) const;
    // Also show the read-out as the view's tooltip (hosts without a status bar; off by default).
    void setHoverToolTip(bool on) { hoverToolTip_ = on; }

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
    void busyChanged(bool busy, const QString& text);
    // The hover read-out changed (empty: nothing under the mouse).
    void hoverChanged(const QString& text);

protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;
    void leaveEvent(QEvent* e) override;

private:
    struct Gl; // renderer + blit framebuffer; keeps glad out of this header

    void releaseGl(); // context about to go: drop every GL resource
    void ensureGlLoaded();
    void setCameraFromTrackball();
    double aspect() const;
    void refitFramingCamera(); // while the document's camera is its default framing
    void showOverlay(const QString& text);
    void keepTarget(int w, int h, const Camera& camera);
    bool heldCoversRun(int w, int h, const Camera& camera) const;
    bool modeMayBeSlow(RenderMode m) const;
    void setBusy(const QString& text);
    void noteClipChange(const RenderSettings& before, const RenderSettings& after);
    void setHover(const QString& text);
    void refreshOverlay(); // shown only while it has lines: no repaint of it per frame otherwise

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
    double maxPaintMs_ = 0.0;
    StepDeadline deadline_;
    double stepDeadlineMs_ = 20.0;
    QLabel* busyLabel_ = nullptr;
    QString busyText_;
    bool busyPending_ = false, busyCursor_ = false, quickPreview_ = true, hasShown_ = false;
    RenderMode lastMode_ = RenderMode::NN;
    int presentedCount_ = 0, paintCount_ = 0;
    Camera presentedCamera_;
    ViewOverlayWidget* overlayLines_ = nullptr;
    std::function<qint64()> clock_;
    struct ClipOutline {
        ClipFace face;
        qint64 untilMs;
    };
    std::vector<ClipOutline> clipOutlines_;
    RenderSettings lastSettings_;
    QString hoverText_;
    bool hoverToolTip_ = false;
};

} // namespace mvr::ui
