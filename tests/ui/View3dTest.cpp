// The 3-D view's overlay and hover read-out in mvr-studio (run under xvfb-run), checked on the
// grabbed view by pixel rules: where glm projects the scene's camera (Camera::view/projection, not
// the overlay's own code), the box, the triad's axes and a moved clip plane's outline carry their
// line colours when asked for and not otherwise; the outline goes after its time on a test clock;
// hovering names the voxel a dense sampling of the pixel's ray finds, and its phantom structure.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "MainWindow.h"
#include "UiTestUtil.h"
#include "../unit/common/DenseRayHit.h"

#include "render/ViewOverlay.h"
#include "render/VoxelPick.h"
#include "ui/SceneDocument.h"
#include "ui/VolumeViewWidget.h"

#include <glm/gtc/matrix_transform.hpp>

#include <QApplication>
#include <QDockWidget>
#include <QImage>
#include <QLabel>
#include <QMouseEvent>
#include <QStatusBar>
#include <QTest>

#include <cmath>
#include <memory>
#include <optional>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {

constexpr int kPhantomSize = 16;

std::unique_ptr<MainWindow> window() {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    PhantomParams p;
    p.size = kPhantomSize;
    if (!w->newPhantom(p)) qFatal("phantom: %s", qPrintable(w->lastError()));
    for (QDockWidget* d : w->findChildren<QDockWidget*>()) d->hide();
    w->resize(480, 400);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
    if (!QTest::qWaitFor([&] { return w->view()->hasFrame(); }, 30000)) qFatal("no first frame");
    return w;
}

// The view as it is on screen: the GL frame with the overlay widget over it (device pixels).
QImage grabView(ui::VolumeViewWidget* v) {
    QApplication::processEvents();
    return v->grab().toImage().convertToFormat(QImage::Format_RGB888);
}

// glm's projection of a world point to the view's pixels (y down).
QPointF glmPixel(const Camera& c, const glm::dvec3& p, const QImage& img) {
    const int w = img.width(), h = img.height();
    const glm::dvec3 win = glm::project(p, c.view(), c.projection(double(w) / h), glm::dvec4(0, 0, w, h));
    return {win.x, h - win.y};
}

bool isColor(QRgb px, OverlayRgb c, int tol = 24) {
    return std::abs(qRed(px) - c[0]) <= tol && std::abs(qGreen(px) - c[1]) <= tol && std::abs(qBlue(px) - c[2]) <= tol;
}

// Whether a pixel within `r` of p carries the colour.
bool colorNear(const QImage& img, QPointF p, OverlayRgb c, int r = 2) {
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const int x = int(std::floor(p.x())) + dx, y = int(std::floor(p.y())) + dy;
            if (x >= 0 && y >= 0 && x < img.width() && y < img.height() && isColor(img.pixel(x, y), c)) return true;
        }
    return false;
}

int countColor(const QImage& img, OverlayRgb c) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) n += int(isColor(img.pixel(x, y), c));
    return n;
}

// Points along the 12 box edges (corners and thirds), projected by glm, inside the image.
std::vector<QPointF> boxPoints(const Camera& c, const glm::dvec3& lo, const glm::dvec3& hi, const QImage& img) {
    std::vector<QPointF> out;
    auto corner = [&](int i) { return glm::dvec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z); };
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit))
                for (double t : {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0}) {
                    const QPointF p = glmPixel(c, corner(i) + (corner(i | bit) - corner(i)) * t, img);
                    if (p.x() >= 3 && p.y() >= 3 && p.x() < img.width() - 3 && p.y() < img.height() - 3) out.push_back(p);
                }
    return out;
}

// The camera moved back so that the whole box is in the view (the framing fits the drawn voxels).
void zoomOut(MainWindow& w) {
    Camera c = w.document()->scene().effectiveCamera();
    c.eye = c.target + (c.eye - c.target) * 1.8;
    w.document()->setCamera(c);
}

void sendMove(QWidget* v, QPointF p) {
    QMouseEvent e(QEvent::MouseMove, p, v->mapToGlobal(p), Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(v, &e);
}

} // namespace

class View3dTest : public QObject {
    Q_OBJECT
private slots:
    void boundingBoxToggle() {
        auto w = window();
        ui::VolumeViewWidget* v = w->view();
        zoomOut(*w);
        const glm::dvec3 hi(kPhantomSize);
        const QImage off = grabView(v);
        const Camera cam = w->document()->scene().effectiveCamera();
        const std::vector<QPointF> pts = boxPoints(cam, glm::dvec3(0.0), hi, off);
        QCOMPARE(pts.size(), std::size_t(48)); // every point in the view
        for (const QPointF& p : pts) QVERIFY2(!colorNear(off, p, kBoxColor), "box colour without show_bbox");
        RenderSettings s = w->document()->scene().settings;
        s.showBbox = true;
        w->document()->setSettings(s);
        const QImage on = grabView(v);
        off.save(uitest::outDir() + QStringLiteral("/view3d-bbox-off.png"));
        on.save(uitest::outDir() + QStringLiteral("/view3d-bbox-on.png"));
        for (const QPointF& p : pts)
            QVERIFY2(colorNear(on, p, kBoxColor), qPrintable(QStringLiteral("no box line at %1,%2").arg(p.x()).arg(p.y())));
        // Only lines: a small share of the view.
        QVERIFY(countColor(on, kBoxColor) < on.width() * on.height() / 10);
    }

    void axesTriadFollowsTheCamera() {
        auto w = window();
        ui::VolumeViewWidget* v = w->view();
        for (int turn = 0; turn < 2; ++turn) {
            if (turn == 1) {
                // Rotate by a left drag: the triad must follow the new camera.
                const QPoint c = v->rect().center();
                QTest::mousePress(v, Qt::LeftButton, Qt::NoModifier, c);
                QMouseEvent drag(QEvent::MouseMove, QPointF(c + QPoint(60, 25)), v->mapToGlobal(QPointF(c + QPoint(60, 25))),
                                 Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
                QApplication::sendEvent(v, &drag);
                QTest::mouseRelease(v, Qt::LeftButton, Qt::NoModifier, c + QPoint(60, 25));
            }
            RenderSettings s = w->document()->scene().settings;
            s.showAxes = false;
            w->document()->setSettings(s);
            const QImage off = grabView(v);
            s.showAxes = true;
            w->document()->setSettings(s);
            const QImage on = grabView(v);
            on.save(uitest::outDir() + QStringLiteral("/view3d-axes-%1.png").arg(turn));
            const Camera cam = w->document()->scene().effectiveCamera();
            const glm::dvec2 o = triadOrigin(on.width(), on.height());
            for (int a = 0; a < 3; ++a) {
                glm::dvec3 e(0.0);
                e[a] = 1e-3;
                const QPointF d = glmPixel(cam, cam.target + e, on) - glmPixel(cam, cam.target, on);
                const double len = std::hypot(d.x(), d.y());
                QVERIFY(len > 0);
                // The screen-plane share of the axis (its length on the triad, as a fraction).
                const glm::dvec3 f = glm::normalize(cam.target - cam.eye);
                const double share = std::sqrt(std::max(0.0, 1.0 - f[a] * f[a]));
                if (share < 0.3) continue; // nearly along the view: too short to find
                for (double t : {0.45, 0.8}) {
                    const QPointF p(o.x + d.x() / len * kTriadLength * share * t, o.y + d.y() / len * kTriadLength * share * t);
                    QVERIFY2(colorNear(on, p, kAxisColors[a]),
                             qPrintable(QStringLiteral("turn %1: axis %2 not at %3,%4").arg(turn).arg(a).arg(p.x()).arg(p.y())));
                    QVERIFY2(!colorNear(off, p, kAxisColors[a], 0),
                             qPrintable(QStringLiteral("axis colour %1 without show_axes").arg(a)));
                }
            }
            // The triad stays in its corner.
            for (int y = 0; y < on.height(); ++y)
                for (int x = 0; x < on.width(); ++x)
                    if (isColor(on.pixel(x, y), kAxisColors[0], 0) && !isColor(off.pixel(x, y), kAxisColors[0], 0))
                        QVERIFY(std::hypot(x + 0.5 - o.x, y + 0.5 - o.y) <= kTriadLength + 3);
        }
    }

    void clipOutlineWhileChangedThenGone() {
        auto w = window();
        ui::VolumeViewWidget* v = w->view();
        zoomOut(*w);
        qint64 now = 5000;
        v->setOverlayClock([&now] { return now; });
        const QImage before = grabView(v);
        const Camera cam = w->document()->scene().effectiveCamera();
        // The plane x = 0.6·N inside the (unclipped in y, z) box: its rectangle's corners and edges.
        const double x = 0.6 * kPhantomSize;
        std::vector<QPointF> pts;
        for (double t : {0.0, 0.33, 0.67, 1.0})
            for (const glm::dvec3& p : {glm::dvec3(x, t * kPhantomSize, 0.0), glm::dvec3(x, t * kPhantomSize, kPhantomSize),
                                        glm::dvec3(x, 0.0, t * kPhantomSize), glm::dvec3(x, kPhantomSize, t * kPhantomSize)})
                pts.push_back(glmPixel(cam, p, before));
        for (const QPointF& p : pts) QVERIFY(!colorNear(before, p, kClipOutlineColor));
        RenderSettings s = w->document()->scene().settings;
        s.clipMax.x = 0.6;
        w->document()->setSettings(s);
        QCOMPARE(v->activeClipFaces().size(), std::size_t(1));
        now += ui::VolumeViewWidget::kClipOutlineMs - 1;
        const QImage during = grabView(v);
        during.save(uitest::outDir() + QStringLiteral("/view3d-clip-outline.png"));
        for (const QPointF& p : pts)
            QVERIFY2(colorNear(during, p, kClipOutlineColor),
                     qPrintable(QStringLiteral("no outline at %1,%2").arg(p.x()).arg(p.y())));
        now += 2; // past kClipOutlineMs after the change
        QVERIFY(v->activeClipFaces().empty());
        const QImage after = grabView(v);
        for (const QPointF& p : pts) QVERIFY2(!colorNear(after, p, kClipOutlineColor), "outline still drawn");
        QCOMPARE(countColor(after, kClipOutlineColor), 0);
        // Another change shows it again.
        s.clipMax.x = 0.55;
        w->document()->setSettings(s);
        QVERIFY(countColor(grabView(v), kClipOutlineColor) > 20);
    }

    void hoverNamesTheVoxelAndItsStructure() {
        auto w = window();
        ui::VolumeViewWidget* v = w->view();
        QLabel* statusLabel = nullptr;
        QString shown;
        connect(v, &ui::VolumeViewWidget::hoverChanged, this, [&](const QString& t) { shown = t; });
        PhantomParams p;
        p.size = kPhantomSize;
        const Phantom ph = makePhantom(p); // the same phantom (deterministic): its labels
        const Scene& s = w->document()->scene();
        const Camera cam = s.effectiveCamera();
        const int W = v->width(), H = v->height(); // device pixel ratio 1 under xvfb
        QCOMPARE(v->devicePixelRatioF(), 1.0);
        int hits = 0, misses = 0;
        for (const QPoint& q : {v->rect().center(), v->rect().center() + QPoint(15, -10), v->rect().center() + QPoint(-20, 12),
                                QPoint(2, 2)}) {
            sendMove(v, QPointF(q) + QPointF(0.5, 0.5));
            const std::optional<glm::ivec3> want = test::denseRayHit(s, cam.pixelRay(q.x(), q.y(), W, H));
            if (!want) {
                ++misses;
                QVERIFY2(v->hoverText().isEmpty(), qPrintable(v->hoverText()));
                continue;
            }
            ++hits;
            const std::int64_t i = s.volume->index(want->x, want->y, want->z);
            const QString region = QString::fromUtf8(phantomLabelName(PhantomLabel(ph.labels[std::size_t(i)])).data());
            const QString voxel = QStringLiteral("voxel (%1, %2, %3)").arg(want->x).arg(want->y).arg(want->z);
            QVERIFY2(v->hoverText().startsWith(voxel + QStringLiteral(" · region ") + region + QStringLiteral(" · ")),
                     qPrintable(v->hoverText() + QStringLiteral(" / expected ") + voxel + QStringLiteral(" ") + region));
            QCOMPARE(shown, v->hoverText());
            // The status bar shows it.
            statusLabel = nullptr;
            for (QLabel* l : w->statusBar()->findChildren<QLabel*>())
                if (l->text() == v->hoverText()) statusLabel = l;
            QVERIFY2(statusLabel, "the read-out is not in the status bar");
        }
        QCOMPARE(hits, 3);
        QCOMPARE(misses, 1);
        QEvent leave(QEvent::Leave);
        QApplication::sendEvent(v, &leave);
        QVERIFY(v->hoverText().isEmpty());
        QVERIFY(shown.isEmpty());
    }
};

MVR_UI_TEST(View3dTest);
#include "View3dTest.moc"
