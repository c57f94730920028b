// mvr-studio stays responsive during a full-data run (run under xvfb-run): a run of `full` on the
// 48³ phantom with the default batch budget, in a window of 900×700.
//  - menus: a mouse press on the File menu title is posted into the event queue (as the X server
//    delivers a user's click) while the run goes; the time until the menu has painted is measured,
//    five times. The median must be ≤ 300 ms.
//  - never black: what the X server shows (QScreen::grabWindow, which does not make the view paint)
//    is captured every 150 ms during the run and after a camera change: every capture must show at
//    least half of the object pixels of the final image.
//  - feedback after a camera change: the very next paint presents an image of the new camera (the
//    quick mode's), not a step of the run; the milliseconds until then are printed.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "MainWindow.h"
#include "UiTestUtil.h"

#include "ui/SceneDocument.h"
#include "ui/VolumeViewWidget.h"

#include <QDockWidget>
#include <QElapsedTimer>
#include <QGuiApplication>
#include <QMenu>
#include <QMenuBar>
#include <QMouseEvent>
#include <QScreen>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <algorithm>
#include <functional>
#include <memory>
#include <vector>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {

// Pixels of the view's area on screen that are drawn (not the background, not the empty view).
int objectPixels(const QImage& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QRgb p = img.pixel(x, y);
            const int m = std::max({qRed(p), qGreen(p), qBlue(p)});
            // The scene background is black; the view without a frame is (41, 41, 46).
            const bool emptyView = std::abs(qRed(p) - 41) <= 2 && std::abs(qGreen(p) - 41) <= 2 &&
                                   std::abs(qBlue(p) - 46) <= 2;
            n += m > 12 && !emptyView;
        }
    return n;
}

QImage onScreen(QWidget* w) {
    const QPoint origin = w->mapToGlobal(QPoint(0, 0));
    QScreen* screen = w->screen();
    return screen->grabWindow(0, origin.x(), origin.y(), w->width(), w->height()).toImage();
}

class PaintWatch : public QObject {
public:
    bool painted = false;
    bool eventFilter(QObject*, QEvent* e) override {
        if (e->type() == QEvent::Paint) painted = true;
        return false;
    }
};

std::unique_ptr<MainWindow> runningWindow(const QString& cache, int size, QSize window,
                                          const std::function<void(MainWindow&)>& before = {}) {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    PhantomParams p;
    p.size = size;
    p.dims = 8;
    if (!w->newPhantom(p)) qFatal("phantom: %s", qPrintable(w->lastError()));
    for (QDockWidget* d : w->findChildren<QDockWidget*>()) d->hide();
    w->resize(window);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
    if (!QTest::qWaitFor([&] { return w->view()->hasFrame(); }, 30000)) qFatal("no first frame");
    QTest::qWait(100);
    if (before) before(*w);
    RenderSettings s = w->document()->scene().settings;
    s.mode = RenderMode::Full;
    s.fullData.indexCache = cache.toStdString();
    w->document()->setSettings(s);
    return w;
}

// Opens and closes the File menu `n` times (while `go`): the mouse press on its title is posted
// into the event queue, as the X server delivers a click; the time until the menu has painted.
std::vector<double> openFileMenu(MainWindow& w, int n, const std::function<bool()>& go) {
    QMenu* file = w.menuBar()->actions().front()->menu();
    const QRect title = w.menuBar()->actionGeometry(w.menuBar()->actions().front());
    std::vector<double> ms;
    for (int i = 0; i < n && go(); ++i) {
        PaintWatch watch;
        file->installEventFilter(&watch);
        QElapsedTimer t;
        t.start();
        QCoreApplication::postEvent(w.menuBar(), new QMouseEvent(QEvent::MouseButtonPress, QPointF(title.center()),
                                                                 QPointF(w.menuBar()->mapToGlobal(title.center())),
                                                                 Qt::LeftButton, Qt::LeftButton, Qt::NoModifier));
        const bool shown = QTest::qWaitFor([&] { return file->isVisible() && watch.painted; }, 20000);
        file->removeEventFilter(&watch);
        if (!shown) qFatal("the File menu did not open within 20 s");
        ms.push_back(double(t.nsecsElapsed()) / 1e6);
        QTest::keyClick(file, Qt::Key_Escape); // as a user closes it (QMenuBar leaves its popup state)
        if (!QTest::qWaitFor([&] { return !file->isVisible(); }, 5000)) qFatal("the File menu did not close");
        QTest::qWait(200);
    }
    return ms;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

QString list(const std::vector<double>& v) {
    QString all;
    for (double m : v) all += QStringLiteral(" %1").arg(m, 0, 'f', 0);
    return all;
}

bool inRun(ui::VolumeViewWidget* v) {
    return v->isRunning() && v->stage() == QLatin1String("positions") && v->progress() < 0.8;
}

} // namespace

class ResponsiveViewTest : public QObject {
    Q_OBJECT
private slots:
    void menusOpenDuringAFullDataRun() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        std::vector<double> idle;
        auto w = runningWindow(cache.path(), 48, QSize(900, 700), [&](MainWindow& win) { idle = openFileMenu(win, 5, [] { return true; }); });
        ui::VolumeViewWidget* view = w->view();
        // The index is built (a worker) before the run proper; then the run goes.
        QVERIFY(QTest::qWaitFor([&] { return inRun(view); }, 120000));
        view->resetPaintStats();
        const std::vector<double> ms = openFileMenu(*w, 5, [&] { return view->isRunning(); });
        const double paintMax = view->maxPaintMs();
        QVERIFY(!ms.empty() && idle.size() == 5);
        qInfo("File menu opened in (ms), idle:%s (median %.0f); during a full-data run:%s (median %.0f, max %.0f); "
              "longest view paint during the run %.0f ms",
              qPrintable(list(idle)), median(idle), qPrintable(list(ms)), median(ms),
              *std::max_element(ms.begin(), ms.end()), paintMax);
        QVERIFY2(ms.size() >= 3, "the run ended before three menus were opened");
        QVERIFY2(median(ms) <= 300.0, "menus open later than 300 ms during a full-data run");
    }

    void neverBlackAndQuickFeedback() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = runningWindow(cache.path(), 24, QSize(400, 340));
        ui::VolumeViewWidget* view = w->view();
        std::vector<QImage> shots;
        QTimer shoot;
        connect(&shoot, &QTimer::timeout, w.get(), [&] { shots.push_back(onScreen(view)); });
        shoot.start(150);
        QVERIFY(QTest::qWaitFor([&] { return inRun(view); }, 120000));
        QTest::qWait(300);
        // A camera change during the run: a left drag posted into the queue.
        const Camera before = w->document()->scene().effectiveCamera();
        int paintsAtChange = -1, paintsAtFeedback = -1;
        auto changed = connect(w->document(), &ui::SceneDocument::cameraChanged, w.get(),
                               [&] { if (paintsAtChange < 0) paintsAtChange = view->paintCount(); });
        QElapsedTimer t;
        t.start();
        const QPointF c(view->width() / 2.0, view->height() / 2.0);
        QCoreApplication::postEvent(view, new QMouseEvent(QEvent::MouseButtonPress, c, view->mapToGlobal(c),
                                                          Qt::LeftButton, Qt::LeftButton, Qt::NoModifier));
        QCoreApplication::postEvent(view, new QMouseEvent(QEvent::MouseMove, c + QPointF(40, 10),
                                                          view->mapToGlobal(c + QPointF(40, 10)), Qt::LeftButton,
                                                          Qt::LeftButton, Qt::NoModifier));
        QCoreApplication::postEvent(view, new QMouseEvent(QEvent::MouseButtonRelease, c + QPointF(40, 10),
                                                          view->mapToGlobal(c + QPointF(40, 10)), Qt::LeftButton,
                                                          Qt::NoButton, Qt::NoModifier));
        QVERIFY(QTest::qWaitFor([&] { return !(w->document()->scene().effectiveCamera() == before) &&
                                             view->presentedCamera() == w->document()->scene().effectiveCamera(); },
                                20000));
        const double feedbackMs = double(t.nsecsElapsed()) / 1e6;
        paintsAtFeedback = view->paintCount();
        disconnect(changed);
        QVERIFY(QTest::qWaitFor([&] { return !view->isRunning(); }, 300000));
        shoot.stop();
        QTest::qWait(200);
        const int final = objectPixels(onScreen(view));
        onScreen(view).save(uitest::outDir() + QStringLiteral("/responsive-final.png"));
        QVERIFY(final > 1000);
        int worst = final, worstIndex = -1;
        for (std::size_t i = 0; i < shots.size(); ++i) {
            const int n = objectPixels(shots[i]);
            if (n < worst) {
                worst = n;
                worstIndex = int(i);
            }
        }
        if (worstIndex >= 0) shots[std::size_t(worstIndex)].save(uitest::outDir() + QStringLiteral("/responsive-worst.png"));
        qInfo("%zu captures during the run; the emptiest shows %d of the final %d object pixels; a frame for the new "
              "camera after %.0f ms, %d paint(s) after the change",
              shots.size(), worst, final, feedbackMs, paintsAtFeedback - paintsAtChange);
        QVERIFY2(2 * worst >= final, "a capture during the run showed less than half of the object (a black frame)");
        // The very next paint shows the new view (no run step before it); its time is printed above
        // (wall time on a machine shared by other jobs: not asserted).
        QCOMPARE(paintsAtFeedback - paintsAtChange, 1);
    }

    // A switch to material-mc (its first frame builds the material volume and the surfaces on the GUI
    // thread): the indicator is shown, and a paint composes it, before the slow frame renders.
    void busyIndicatorBeforeASlowModeSwitch() {
        auto w = std::make_unique<MainWindow>();
        w->setDialogsEnabled(false);
        PhantomParams p;
        p.size = 48;
        p.dims = 8;
        QVERIFY(w->newPhantom(p));
        w->resize(700, 500);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(QTest::qWaitFor([&] { return view->hasFrame() && view->busyText().isEmpty(); }, 30000));
        int rendersAtBusy = -1, paintsAtBusy = -1, paintsAtFrame = -1;
        QString text;
        connect(view, &ui::VolumeViewWidget::busyChanged, w.get(), [&](bool on, const QString& t) {
            if (on) {
                rendersAtBusy = view->renderCount();
                paintsAtBusy = view->paintCount();
                text = t;
            }
        });
        connect(view, &ui::VolumeViewWidget::frameRendered, w.get(), [&](double) {
            if (paintsAtFrame < 0 && rendersAtBusy >= 0) paintsAtFrame = view->paintCount();
        });
        RenderSettings s = w->document()->scene().settings;
        s.mode = RenderMode::MaterialMC;
        QElapsedTimer t;
        t.start();
        w->document()->setSettings(s);
        QCOMPARE(view->busyText(), QStringLiteral("Preparing material-mc…"));
        QVERIFY(QTest::qWaitFor([&] { return view->busyText().isEmpty(); }, 60000));
        const double ms = double(t.nsecsElapsed()) / 1e6;
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        qInfo("material-mc's first frame after %.0f ms; the indicator was painted %d paint(s) before it", ms,
              paintsAtFrame - paintsAtBusy - 1);
        QCOMPARE(text, QStringLiteral("Preparing material-mc…"));
        QCOMPARE(view->renderCount(), rendersAtBusy + 1);
        // The paint that composed the indicator came before the one that rendered the frame.
        QVERIFY(paintsAtFrame - paintsAtBusy >= 2);
    }
};

MVR_UI_TEST(ResponsiveViewTest);
#include "ResponsiveViewTest.moc"
