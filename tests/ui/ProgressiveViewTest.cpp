// Progressive full-data rendering in mvr-studio's view (run under xvfb-run), on the 16³ phantom
// with a 1 MB batch budget (many small batches): the view takes one renderer step per paint with
// events processed in between, reports the index stage and a non-decreasing progress that ends
// at 1, and its final image equals a headless Renderer::render of the scene; Cancel stops the
// steps and keeps the partial image, the next change resumes; a camera move restarts the run; a
// TF colour edit re-composites without a neighbour search.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "MainWindow.h"
#include "UiTestUtil.h"

#include "ui/FullDataProgressWidget.h"
#include "ui/SceneDocument.h"
#include "ui/VolumeViewWidget.h"

#include <algorithm>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QProgressBar>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <cmath>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {

constexpr int kPhantomSize = 16;

struct Progress {
    double fraction;
    QString stage;
};

// A small window (docks hidden) that has shown its first frame at its final size; then `mode`
// with a 1 MB batch budget and the index cache in `cacheDir`.
std::unique_ptr<MainWindow> fullDataWindow(const QString& cacheDir, RenderMode mode = RenderMode::Full,
                                           int phantomSize = kPhantomSize) {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    PhantomParams p;
    p.size = phantomSize;
    if (!w->newPhantom(p)) qFatal("phantom: %s", qPrintable(w->lastError()));
    for (QDockWidget* d : w->findChildren<QDockWidget*>()) d->hide();
    w->resize(260, 280);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
    if (!QTest::qWaitFor([&] { return w->view()->hasFrame(); }, 30000)) qFatal("no first frame");
    QTest::qWait(50); // layout settled: the run below is not restarted by a resize
    // The camera these tests were sized for (the framing before Camera::framing fitted the view:
    // from +z at 2·N), so a run's ray count stays what their time limits assume.
    Camera cam;
    cam.target = glm::dvec3(phantomSize / 2.0);
    cam.eye = cam.target + glm::dvec3(0.0, 0.0, 2.0 * phantomSize);
    w->document()->setCamera(cam);
    RenderSettings s = w->document()->scene().settings;
    s.mode = mode;
    s.fullData.memoryBudgetMB = 1;
    s.fullData.indexCache = cacheDir.toStdString();
    w->document()->setSettings(s);
    return w;
}

bool waitForRunEnd(ui::VolumeViewWidget* v, int steps) {
    return QTest::qWaitFor([&] { return (!v->isRunning() && v->stepCount() > steps) || !v->errorText().isEmpty(); },
                           60000);
}

QSize frameSize(const ui::VolumeViewWidget* v) {
    return {int(v->width() * v->devicePixelRatioF()), int(v->height() * v->devicePixelRatioF())};
}

// Runs `fn` between two steps, after step `n` at the earliest: posted from the end of a step,
// it is handled before the view's next step, as a user's click or drag would be.
void betweenSteps(ui::VolumeViewWidget* view, int n, std::function<void()> fn) {
    auto posted = std::make_shared<bool>(false);
    QObject::connect(view, &ui::VolumeViewWidget::frameRendered, view, [=](double) {
        if (*posted || view->stepCount() < n) return;
        *posted = true;
        QTimer::singleShot(0, view, fn);
    });
}

// The view's image against a headless render of the document's scene and camera.
uitest::Diff againstHeadless(MainWindow& w, const QString& name) {
    const QImage frame = w.view()->grabFramebuffer();
    const Scene& scene = w.document()->scene();
    std::string error;
    const QSize size = frameSize(w.view());
    const QImage ref =
        uitest::toQImage(uitest::headlessRender(scene, scene.effectiveCamera(), size.width(), size.height(), error));
    if (!error.empty()) qFatal("headless render: %s", error.c_str());
    frame.save(uitest::outDir() + QStringLiteral("/%1.png").arg(name));
    ref.save(uitest::outDir() + QStringLiteral("/%1-headless.png").arg(name));
    return uitest::compare(frame, ref, 2);
}

// Pixels that are not the background (the scene's is opaque black by default).
int drawnPixels(const QImage& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) n += (img.pixel(x, y) & 0xffffff) != 0;
    return n;
}

} // namespace

class ProgressiveViewTest : public QObject {
    Q_OBJECT
private slots:
    void rendersProgressivelyToTheHeadlessImage() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path());
        ui::VolumeViewWidget* view = w->view();
        std::vector<Progress> events;
        std::vector<bool> running;
        bool barShown = false, posted = false;
        int stepsWhenEventRan = -1;
        // Connected after the window's own (the status bar widget), so it sees what they show.
        connect(view, &ui::VolumeViewWidget::progressChanged, w.get(), [&](double f, const QString& stage) {
            events.push_back({f, stage});
            if (stage != QLatin1String("positions") || f >= 1.0) return;
            const QProgressBar* bar = w->runProgress()->bar();
            const bool shows = w->runProgress()->isVisible() && bar->value() == int(std::lround(f * bar->maximum()));
            barShown = barShown || shows;
            if (!posted) {
                // Posted from inside a step: it runs before the run ends only if events are
                // handled between steps.
                posted = true;
                QTimer::singleShot(0, w.get(), [&] { stepsWhenEventRan = view->stepCount(); });
            }
        });
        connect(view, &ui::VolumeViewWidget::runningChanged, w.get(), [&](bool on) { running.push_back(on); });
        QVERIFY(waitForRunEnd(view, 0));
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        qInfo("%d steps, %zu progress reports", view->stepCount(), events.size());

        QVERIFY(view->stepCount() > 2);
        QVERIFY(stepsWhenEventRan >= 1 && stepsWhenEventRan < view->stepCount());
        QCOMPARE(running, (std::vector<bool>{true, false}));
        QVERIFY(!w->runProgress()->isVisible());
        QVERIFY(barShown);
        // The index stage first (announced before the step that builds it), then the run.
        QVERIFY(!events.empty());
        QCOMPARE(events.front().stage, QStringLiteral("index"));
        bool indexStage = false;
        std::size_t i = 0;
        for (; i < events.size() && events[i].stage != QLatin1String("positions"); ++i)
            indexStage = indexStage || events[i].stage.startsWith(QLatin1String("index:"));
        QVERIFY2(indexStage, "no index:<stage> report (the index was built in a fresh cache folder)");
        double last = 0.0;
        int reports = 0;
        for (; i < events.size(); ++i) {
            QCOMPARE(events[i].stage, QStringLiteral("positions"));
            QVERIFY2(events[i].fraction >= last, "progress went back within one run");
            last = events[i].fraction;
            ++reports;
        }
        QVERIFY(reports > 2);
        QCOMPARE(last, 1.0);
        QCOMPARE(view->progress(), 1.0);

        const int steps = view->stepCount();
        const uitest::Diff d = againstHeadless(*w, QStringLiteral("progressive-full"));
        qInfo("final frame: %lld of %lld pixels over 2/255 (max %d)", qlonglong(d.over), qlonglong(d.pixels),
              d.maxDiff);
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the progressive image differs from the headless render");
        QVERIFY(drawnPixels(w->view()->grabFramebuffer()) > 1000);
        QCOMPARE(view->stepCount(), steps); // repaints of a finished run take no step
    }

    // The index is built on a worker thread: the GUI thread keeps handling events (a 2 ms timer
    // ticks) and the index stages arrive with fractions inside (0, 1) while the view waits; then
    // the run renders to the headless image.
    void indexIsBuiltOffTheGuiThread() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path(), RenderMode::Full, 28);
        ui::VolumeViewWidget* view = w->view();
        int ticksWhileObtaining = 0, inside = 0;
        bool sawWaiting = false;
        QTimer tick;
        QObject::connect(&tick, &QTimer::timeout, view, [&] {
            if (view->isObtainingIndex()) {
                ++ticksWhileObtaining;
                sawWaiting = true;
            }
        });
        QObject::connect(view, &ui::VolumeViewWidget::progressChanged, view, [&](double f, const QString& st) {
            if (st.startsWith(QLatin1String("index:")) && f > 0.0 && f < 1.0) ++inside;
        });
        tick.start(2);
        QVERIFY(waitForRunEnd(view, 0));
        tick.stop();
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        QVERIFY(sawWaiting);
        qInfo("timer ticks while the index was being obtained: %d; index reports inside (0, 1): %d",
              ticksWhileObtaining, inside);
        QVERIFY2(ticksWhileObtaining >= 2, "the GUI thread did not run while the index was built");
        QVERIFY(inside >= 1);
        QVERIFY(!view->isObtainingIndex());
        const uitest::Diff d = againstHeadless(*w, QStringLiteral("progressive-index"));
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the image differs from the headless render");
    }

    void fieldIsBuiltOffTheGuiThread() {
        // field_factor 2: the position field (8× the voxels) used to be built inside paintGL,
        // freezing the window with a dead Cancel button. Now a worker builds it; the GUI thread
        // keeps running, "field" progress arrives, and the image is the headless one.
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path(), RenderMode::Full, 24);
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForRunEnd(view, 0)); // the index and a first run, without the field
        int ticksWhileBuilding = 0, fieldReports = 0;
        QTimer tick;
        QObject::connect(&tick, &QTimer::timeout, view, [&] { ticksWhileBuilding += view->isBuildingField(); });
        QObject::connect(view, &ui::VolumeViewWidget::progressChanged, view, [&](double f, const QString& st) {
            if (st == QLatin1String("field") && f > 0.0 && f < 1.0) ++fieldReports;
        });
        tick.start(2);
        RenderSettings s = w->document()->scene().settings;
        s.fullData.fieldFactor = 2;
        const int steps = view->stepCount();
        w->document()->setSettings(s);
        QVERIFY(QTest::qWaitFor([&] { return view->isBuildingField() || !view->errorText().isEmpty(); }, 20000));
        QVERIFY(waitForRunEnd(view, steps));
        tick.stop();
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        qInfo("timer ticks while the field was built: %d; field reports inside (0, 1): %d", ticksWhileBuilding,
              fieldReports);
        QVERIFY2(ticksWhileBuilding >= 2, "the GUI thread did not run while the field was built");
        QVERIFY(fieldReports >= 1);
        QVERIFY(!view->isBuildingField());
        QVERIFY(w->view()->hasFrame());
        const uitest::Diff d = againstHeadless(*w, QStringLiteral("progressive-field"));
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the image differs from the headless render");
    }

    void closingStopsTheIndexBuild() {
        // Quitting while the index is built used to wait for the whole build (minutes on large
        // data, with the window already gone); now the build stops at its next report and
        // nothing half-built is saved.
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path(), RenderMode::Full, 56);
        ui::VolumeViewWidget* view = w->view();
        double added = 0.0;
        QObject::connect(view, &ui::VolumeViewWidget::progressChanged, view, [&](double f, const QString& st) {
            if (st == QLatin1String("index:add")) added = f;
        });
        QVERIFY(QTest::qWaitFor([&] { return added > 0.02; }, 60000));
        QVERIFY(view->isObtainingIndex());
        QElapsedTimer t;
        t.start();
        w.reset();
        qInfo("the window closed %.2f s after the build reported %.0f %% added", double(t.elapsed()) / 1000.0,
              100.0 * added);
        for (const QFileInfo& f : QDir(cache.path()).entryInfoList(QDir::Files | QDir::NoDotAndDotDot))
            QFAIL(qPrintable(QStringLiteral("left in the cache: ") + f.fileName()));
    }

    void cancelKeepsThePartialImageAndResumes() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path(), RenderMode::MaterialFull);
        ui::VolumeViewWidget* view = w->view();
        bool clicked = false, barShown = false;
        betweenSteps(view, 2, [&] {
            barShown = w->runProgress()->isVisible();
            QTest::mouseClick(w->runProgress()->cancelButton(), Qt::LeftButton);
            clicked = true;
        });
        QVERIFY(QTest::qWaitFor([&] { return clicked || (view->stepCount() > 0 && !view->isRunning()); }, 60000));
        QVERIFY(clicked);
        QVERIFY(barShown);
        QVERIFY(!view->isRunning());
        QVERIFY(!w->runProgress()->isVisible());
        const int steps = view->stepCount();
        QCOMPARE(steps, 2);
        const double cancelledAt = view->progress();
        QVERIFY(cancelledAt > 0.0 && cancelledAt < 1.0);
        QTest::qWait(300);
        view->update(); // a repaint shows the partial image and takes no step
        QTest::qWait(100);
        QCOMPARE(view->stepCount(), steps);
        QVERIFY(view->hasFrame());
        QVERIFY(view->errorText().isEmpty());
        const QImage partial = view->grabFramebuffer();
        QCOMPARE(view->stepCount(), steps);
        const int drawn = drawnPixels(partial);
        qInfo("cancelled after %d steps at %.3f: %d pixels drawn", steps, cancelledAt, drawn);
        QVERIFY(drawn > 0);

        // A TF edit keeps the positions: the run resumes where it stopped and completes.
        std::vector<double> fractions;
        connect(view, &ui::VolumeViewWidget::progressChanged, w.get(), [&](double f, const QString& stage) {
            if (stage == QLatin1String("positions")) fractions.push_back(f);
        });
        w->document()->editTf("recolour", [](TransferFunction& tf) {
            for (int from = 0; from <= tf.regionCount(); ++from)
                for (int to = 0; to <= tf.regionCount(); ++to) {
                    Rgba c = tf.transitions().at(from, to);
                    c.r = 1.f - c.r;
                    tf.setTransition(from, to, c);
                }
        });
        QVERIFY(waitForRunEnd(view, steps));
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        QVERIFY(!fractions.empty());
        QVERIFY2(fractions.front() >= cancelledAt, "the resumed run started over");
        QCOMPARE(view->progress(), 1.0);
        // The partial image already shows waiting pixels filled from their block corners
        // (render/PreviewFill.h), so "more pixels drawn" is no test of completion: the image changed,
        // and it is the headless render.
        QVERIFY(view->grabFramebuffer() != partial);
        const uitest::Diff d = againstHeadless(*w, QStringLiteral("progressive-cancel-resume"));
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the resumed image differs from the headless render");
    }

    void cameraMoveRestartsTheRun() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path());
        ui::VolumeViewWidget* view = w->view();
        double before = -1.0;
        std::int64_t raysBefore = 0;
        int steps = 0;
        std::vector<double> fractions;
        betweenSteps(view, 2, [&] {
            QVERIFY(view->isRunning());
            before = view->progress();
            raysBefore = view->fullDataStats().rays;
            steps = view->stepCount();
            connect(view, &ui::VolumeViewWidget::progressChanged, w.get(), [&](double f, const QString& stage) {
                if (stage == QLatin1String("positions")) fractions.push_back(f);
            });
            const QPoint c = view->rect().center();
            QTest::mousePress(view, Qt::LeftButton, {}, c);
            QTest::mouseMove(view, c + QPoint(25, 10));
            QTest::mouseRelease(view, Qt::LeftButton, {}, c + QPoint(25, 10));
        });
        QVERIFY(QTest::qWaitFor([&] { return before >= 0.0 || (view->stepCount() > 0 && !view->isRunning()); }, 60000));
        QVERIFY(before > 0.0 && before < 1.0);
        QVERIFY(view->isRunning());
        QVERIFY(waitForRunEnd(view, steps));
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        QVERIFY(!fractions.empty());
        qInfo("progress %.3f before the move, %.3f after its first step; rays %lld → %lld", before, fractions.front(),
              qlonglong(raysBefore), qlonglong(view->fullDataStats().rays));
        QVERIFY2(fractions.front() < before, "the camera move did not start a new run");
        QCOMPARE(view->progress(), 1.0);
        const uitest::Diff d = againstHeadless(*w, QStringLiteral("progressive-camera"));
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the image after the move differs from the headless one");
    }

    // ef only changes how the index is searched: a new run, but no index stage (no job, no
    // deferred frame); efConstruction changes the index: the stage is announced again.
    void searchOnlyEditKeepsTheIndex() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path());
        ui::VolumeViewWidget* view = w->view();
        RenderSettings s = w->document()->scene().settings;
        s.fullData.backend = AnnBackend::Hnsw;
        s.fullData.exactMaxPoints = 0;
        s.fullData.efConstruction = 40; // quick to build
        w->document()->setSettings(s);
        QVERIFY(waitForRunEnd(view, 0));
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        std::vector<QString> stages;
        connect(view, &ui::VolumeViewWidget::progressChanged, w.get(),
                [&](double, const QString& stage) { stages.push_back(stage); });
        auto runWith = [&](auto edit) {
            stages.clear();
            const int steps = view->stepCount();
            RenderSettings t = w->document()->scene().settings;
            edit(t.fullData);
            w->document()->setSettings(t);
            return QTest::qWaitFor([&] { return view->stepCount() > steps && !view->isRunning(); }, 60000);
        };
        auto announcesIndex = [&] {
            return std::any_of(stages.begin(), stages.end(),
                               [](const QString& st) { return st.startsWith(QLatin1String("index")); });
        };
        QVERIFY(runWith([](FullDataParams& p) { p.ef += 7; }));
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        QVERIFY(!stages.empty()); // a new run (ef is a position input) …
        QVERIFY2(!announcesIndex(), qPrintable(stages.front())); // … on the same index
        QVERIFY(runWith([](FullDataParams& p) { p.efConstruction += 8; }));
        QVERIFY(announcesIndex());
    }

    void tfEditRecompositesWithoutSearch() {
        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        auto w = fullDataWindow(cache.path());
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForRunEnd(view, 0));
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        const pipeline::PipelineStats before = view->fullDataStats();
        QVERIFY(before.counts.queries() > 0);
        const int steps = view->stepCount(), renders = view->renderCount();
        const QImage old = view->grabFramebuffer();

        // Colours only (the opacity decides early ray termination: no ray resumes).
        w->document()->editTf("recolour", [](TransferFunction& tf) {
            for (int r = 0; r < tf.regionCount(); ++r) {
                Rgba c = tf.region(r).color;
                std::swap(c.r, c.b);
                c.g = 1.f - c.g;
                tf.setRegionColor(r, c);
            }
        });
        QVERIFY(QTest::qWaitFor([&] { return view->renderCount() > renders && !view->isRunning(); }, 30000));
        QTest::qWait(50);
        QCOMPARE(view->stepCount(), steps + 1);
        const pipeline::PipelineStats after = view->fullDataStats();
        QCOMPARE(after.counts.queries(), before.counts.queries());
        QCOMPARE(after.counts.total(), before.counts.total());
        QCOMPARE(after.waves, before.waves);
        QCOMPARE(after.rays, before.rays);
        const QImage recoloured = view->grabFramebuffer();
        QVERIFY(uitest::compare(old, recoloured, 16).over > 100);
        const uitest::Diff d = againstHeadless(*w, QStringLiteral("progressive-recolour"));
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the re-composite differs from the headless render");
    }
};

MVR_UI_TEST(ProgressiveViewTest);
#include "ProgressiveViewTest.moc"
