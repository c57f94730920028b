#pragma once
// The volume view (QOpenGLWidget): hosts the one shared mvr::Renderer, renders the document's
// scene into the renderer's float target and blits it to the widget. Renders only when what it
// shows changed (TF, settings, camera, data, size). Trackball camera (SPEC §B.8.2): left drag
// rotates, right drag pans, the wheel zooms; every change is written to the scene's camera.
// Errors (a mode this build cannot render, missing data, GL failures) are shown as overlay text.
//
// Include this header after any glad/render header in one translation unit: Qt's qopengl.h must
// not come before glad's gl.h.
#include "core/Camera.h"
#include "core/RenderSettings.h"
#include "core/Revision.h"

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

public slots:
    // Trackball reset (volume centre, distance 2·W), written to the scene.
    void resetCamera();

signals:
    void frameRendered(double gpuMs);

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

    void releaseGl(); // context about to go: drop every GL resource
    void ensureGlLoaded();
    FrameKey currentKey(int w, int h) const;
    void setCameraFromTrackball();
    void showOverlay(const QString& text);
    // Hook for progressive modes (full-data pipeline): true while a run has batches left, so
    // paintGL schedules the next frame. Nothing progressive renders yet.
    bool progressPending() const { return false; }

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
};

} // namespace mvr::ui
