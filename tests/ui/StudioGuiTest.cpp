// mvr-studio's MainWindow with a real GL context (run under xvfb-run): the first rendered frame
// equals a headless render of the same scene, settings and camera; frames render only on change;
// every mode either renders or explains why not; a replaced context (undocking) re-creates the GL
// resources; and a screenshot of the whole window matches tests/ui/refs/studio.png.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "MainWindow.h"
#include "UiTestUtil.h"

#include "ui/SceneDocument.h"
#include "ui/SettingsPanel.h"
#include "ui/TfCanvas.h"
#include "ui/TfEditorWidget.h"
#include "ui/VolumeViewWidget.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>

#include <memory>
#include <set>

using namespace mvr;
using mvr::studio::MainWindow;
using uitest::compare;
using uitest::Diff;
using uitest::headlessRender;
using uitest::outDir;
using uitest::toQImage;

namespace {

constexpr int kPhantomSize = 24;
const QSize kWindowSize(1280, 800);
// Share of the volume view's pixels that may differ from the reference by more than 16/255.
constexpr double kViewScreenshotFraction = 0.002;

std::unique_ptr<MainWindow> phantomWindow(int size = kPhantomSize) {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    w->resize(kWindowSize);
    PhantomParams p;
    p.size = size;
    if (!w->newPhantom(p)) qFatal("phantom: %s", qPrintable(w->lastError()));
    return w;
}

} // namespace

class StudioGuiTest : public QObject {
    Q_OBJECT

    // Waits until the view attempted a render after `attempts` (or timed out).
    static bool waitForAttempt(ui::VolumeViewWidget* v, int attempts) {
        return QTest::qWaitFor([&] { return v->renderAttempts() > attempts; }, 30000);
    }

private slots:
    void firstFrameMatchesHeadless() {
        auto w = phantomWindow();
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForAttempt(view, 0));
        QTest::qWait(50); // let layout settle; a resize renders again at the final size
        QVERIFY2(view->errorText().isEmpty(), qPrintable(view->errorText()));
        QVERIFY(view->hasFrame());
        qInfo("GL: %s", qPrintable(view->glDescription()));

        // The state the user sees: the settings panel, the scene's camera.
        const RenderSettings shown = w->settingsPanel()->panelState();
        const std::string diff = uitest::settingsDifference(shown, w->document()->scene().settings, 0.5e-4);
        QVERIFY2(diff.empty(), diff.c_str());
        Scene scene = w->document()->scene(); // shares the loaded data
        scene.settings = shown;
        const Camera camera = scene.effectiveCamera();

        const QImage frame = view->grabFramebuffer();
        const int fw = int(view->width() * view->devicePixelRatioF()), fh = int(view->height() * view->devicePixelRatioF());
        QCOMPARE(frame.size(), QSize(fw, fh));
        std::string error;
        const io::Image8 ref = headlessRender(scene, camera, fw, fh, error);
        QVERIFY2(error.empty(), error.c_str());
        const QImage refImage = toQImage(ref);
        frame.save(outDir() + QStringLiteral("/first-frame.png"));
        refImage.save(outDir() + QStringLiteral("/first-frame-headless.png"));
        const Diff d = compare(frame, refImage, 2);
        qInfo("first frame %dx%d: %lld of %lld pixels over 2/255 (max %d)", fw, fh, qlonglong(d.over), qlonglong(d.pixels),
              d.maxDiff);
        QVERIFY2(double(d.over) <= 0.001 * double(d.pixels), "the view's first frame differs from the headless render");
        // Not a trivially empty picture.
        std::set<QRgb> colours;
        for (int y = 0; y < frame.height(); y += 7)
            for (int x = 0; x < frame.width(); x += 7) colours.insert(frame.pixel(x, y));
        QVERIFY(colours.size() > 20);
    }

    void rendersOnlyOnChange() {
        auto w = phantomWindow();
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForAttempt(view, 0));
        QTest::qWait(100);
        const int frames = view->renderCount();
        view->update(); // a repaint without a change re-blits the last frame
        QTest::qWait(100);
        QCOMPARE(view->renderCount(), frames);
        (void)view->grabFramebuffer();
        QCOMPARE(view->renderCount(), frames);

        w->document()->editTf("recolour", [](TransferFunction& tf) { tf.setRegionColor(0, {1.f, 0.f, 0.f, 0.5f}); });
        QVERIFY(QTest::qWaitFor([&] { return view->renderCount() == frames + 1; }, 20000));

        // Left drag rotates by exactly the trackball rule (docs/decisions.md K1).
        TrackballCamera expected(*w->document()->scene().camera);
        expected.rotate(20, -10);
        const QPoint c = view->rect().center();
        QTest::mousePress(view, Qt::LeftButton, {}, c);
        QTest::mouseMove(view, c + QPoint(20, -10));
        QTest::mouseRelease(view, Qt::LeftButton, {}, c + QPoint(20, -10));
        const Camera got = *w->document()->scene().camera;
        QVERIFY(glm::length(got.eye - expected.camera().eye) < 1e-9);
        QVERIFY(glm::length(got.up - expected.camera().up) < 1e-9);
        QVERIFY(QTest::qWaitFor([&] { return view->renderCount() == frames + 2; }, 20000));
        // Wheel zoom: 12 units per notch.
        const double before = view->trackball().distance();
        QWheelEvent wheel(QPointF(c), view->mapToGlobal(QPointF(c)), QPoint(), QPoint(0, 120), Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(view, &wheel);
        QCOMPARE(view->trackball().distance(), before - 12.0);
        QVERIFY(QTest::qWaitFor([&] { return view->renderCount() == frames + 3; }, 20000));
        QVERIFY(w->document()->isDirty());
    }

    void everyModeRendersOrExplains() {
        // A small phantom in a small view: nine modes (the full-data ones search per sample) on
        // two shared cores. The docks are hidden; their widgets still drive the scene.
        auto w = phantomWindow(12);
        for (QDockWidget* d : w->findChildren<QDockWidget*>()) d->hide();
        w->resize(260, 280);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForAttempt(view, 0));
        QComboBox* modes = w->settingsPanel()->modeBox();
        int rendered = 0;
        for (int i = 0; i < modes->count(); ++i) {
            const RenderMode m = *parseRenderMode(modes->itemData(i).toString().toStdString());
            if (m == w->document()->scene().settings.mode) continue;
            const int attempts = view->renderAttempts();
            QElapsedTimer timer;
            timer.start();
            modes->setCurrentIndex(i);
            QCOMPARE(w->document()->scene().settings.mode, m);
            QVERIFY2(waitForAttempt(view, attempts), renderModeName(m).data());
            qInfo("%s: %lld ms", renderModeName(m).data(), qlonglong(timer.elapsed()));
            QTest::qWait(20);
            const QString err = view->errorText();
            if (err.isEmpty()) {
                QVERIFY(view->hasFrame());
                ++rendered;
            } else {
                // A mode this build cannot render says so in the view instead of crashing.
                QVERIFY(!view->hasFrame());
                const QLabel* overlay = view->findChild<QLabel*>();
                QVERIFY(overlay && overlay->isVisible());
                QCOMPARE(overlay->text(), err);
                qInfo("%s: %s", renderModeName(m).data(), qPrintable(err));
            }
        }
        QVERIFY(rendered >= 3); // nn, preclass, mip at least (embedded is the start mode)
        QVERIFY(w->view()->width() < 300);
    }

    void contextReplacementRecreatesResources() {
        auto w = phantomWindow();
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForAttempt(view, 0));
        QTest::qWait(50);
        const QImage before = view->grabFramebuffer();
        const int inits = view->glInitCount();
        // Undock: the view moves to a top-level window of its own, Qt gives it a new context.
        w->takeCentralWidget();
        view->setParent(nullptr);
        view->resize(before.size());
        view->show();
        QVERIFY(QTest::qWaitForWindowExposed(view));
        QVERIFY(QTest::qWaitFor([&] { return view->glInitCount() > inits && view->hasFrame(); }, 20000));
        const QImage after = view->grabFramebuffer();
        QCOMPARE(after.size(), before.size());
        const Diff d = compare(before, after, 2);
        QVERIFY2(d.over == 0, "a re-created context renders the same frame");
        // And back (dock): works again.
        const int inits2 = view->glInitCount();
        w->setCentralWidget(view);
        QVERIFY(QTest::qWaitFor([&] { return view->glInitCount() > inits2 && view->hasFrame(); }, 20000));
        QVERIFY(view->errorText().isEmpty());
    }

    void saveAndReopenThroughTheWindow() {
        // The user's work (TF, camera, settings) goes into the scene JSON; the generated phantom's
        // data is written next to it; reopening restores all of it (docs/decisions.md D21).
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        auto w = phantomWindow();
        w->document()->editTf("paint", [](TransferFunction& tf) {
            TfRegion r;
            r.shape = RegionShape::Polygon;
            r.polygon = {{0.1, 0.1}, {0.4, 0.15}, {0.3, 0.45}};
            r.color = {0.2f, 0.9f, 0.4f, 0.3f};
            tf.addRegion(r);
            tf.setTransition(0, tf.regionCount(), {1.f, 1.f, 1.f, 0.8f});
        });
        w->settingsPanel()->modeBox()->setCurrentIndex(0);
        TrackballCamera tb(*w->document()->scene().camera);
        tb.rotate(30, 10);
        w->document()->setCamera(tb.camera());
        QVERIFY(w->isWindowModified() || w->document()->isDirty());
        const QString path = dir.filePath(QStringLiteral("work.json"));
        QVERIFY2(w->saveTo(path), qPrintable(w->lastError()));
        QVERIFY(!w->document()->isDirty());
        QVERIFY(QFile::exists(dir.filePath(QStringLiteral("work.volume.nrrd"))));

        MainWindow again;
        again.setDialogsEnabled(false);
        QVERIFY2(again.openScene(path), qPrintable(again.lastError()));
        const Scene& a = again.document()->scene();
        const Scene& b = w->document()->scene();
        QVERIFY(a.tf == b.tf);
        QVERIFY(a.settings == b.settings);
        QVERIFY(*a.camera == *b.camera);
        QCOMPARE(again.settingsPanel()->modeBox()->currentIndex(), 0);
        QCOMPARE(a.volume->values(), b.volume->values());

        // A value typed into a box but not committed (no Enter, focus still there) is saved, and
        // it makes the document dirty, so quitting asks.
        w->show();
        w->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.get()));
        QDoubleSpinBox* step = w->settingsPanel()->stepBox();
        const double before = w->document()->scene().settings.stepSize;
        QVERIFY(before != 0.75);
        step->setFocus();
        QTRY_VERIFY(step->hasFocus());
        step->selectAll();
        QTest::keyClicks(step, QStringLiteral("0.75"));
        QCOMPARE(w->document()->scene().settings.stepSize, before); // not committed yet
        QVERIFY(!w->document()->isDirty());
        const QString typed = dir.filePath(QStringLiteral("typed.json"));
        QVERIFY2(w->saveTo(typed), qPrintable(w->lastError()));
        QCOMPARE(w->document()->scene().settings.stepSize, 0.75);
        MainWindow third;
        third.setDialogsEnabled(false);
        QVERIFY2(third.openScene(typed), qPrintable(third.lastError()));
        QCOMPARE(third.document()->scene().settings.stepSize, 0.75);

        // A bad file: the window keeps its scene and reports the whole InputError text.
        const QString bad = dir.filePath(QStringLiteral("bad.json"));
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"mvr_scene": 1, "volume": {"file": "work.volume.nrrd"}, "embedding": {"file": "nope.npy"}})");
        f.close();
        QVERIFY(!again.openScene(bad));
        QVERIFY2(again.lastError().contains(QStringLiteral("nope.npy")), qPrintable(again.lastError()));
        QVERIFY(again.document()->scene().tf == b.tf);
    }

    void screenshotMatchesReference() {
        auto w = phantomWindow();
        w->tfEditor()->canvas()->setSelectedRegion(2);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QVERIFY(waitForAttempt(w->view(), 0));
        QTest::qWait(200);
        QVERIFY(w->view()->hasFrame());
        const QImage shot = w->grab().toImage().convertToFormat(QImage::Format_RGB32);
        QCOMPARE(shot.size(), kWindowSize);
        shot.save(outDir() + QStringLiteral("/studio.png"));
        const QString refPath = QStringLiteral(MVR_SOURCE_DIR "/tests/ui/refs/studio.png");
        if (qEnvironmentVariableIsSet("MVR_UPDATE_UI_REFS")) {
            QVERIFY(shot.save(refPath));
            qInfo("wrote %s", qPrintable(refPath));
            return;
        }
        QImage ref(refPath);
        QVERIFY2(!ref.isNull(), qPrintable(QStringLiteral("no reference image %1; create it with: "
                                                          "MVR_UPDATE_UI_REFS=1 ctest -R ui.studio.screenshot")
                                               .arg(refPath)));
        QCOMPARE(ref.size(), shot.size());
        const Diff d = compare(shot, ref, 16);
        qInfo("screenshot: %lld of %lld pixels over 16/255 (%.2f %%)", qlonglong(d.over), qlonglong(d.pixels),
              100.0 * double(d.over) / double(d.pixels));
        // The volume view on its own: the window-wide bound above leaves room for fonts and styles,
        // which the view does not have, so a wrong volume (or TF, or camera) must fail here.
        const QRect vr(w->view()->mapTo(w.get(), QPoint(0, 0)), w->view()->size());
        QVERIFY(QRect(QPoint(0, 0), shot.size()).contains(vr));
        const Diff dv = compare(shot.copy(vr), ref.copy(vr), 16);
        qInfo("screenshot view %dx%d: %lld of %lld pixels over 16/255 (%.3f %%), max %d", vr.width(), vr.height(),
              qlonglong(dv.over), qlonglong(dv.pixels), 100.0 * double(dv.over) / double(dv.pixels), dv.maxDiff);
        QVERIFY2(double(dv.over) <= kViewScreenshotFraction * double(dv.pixels),
                 qPrintable(QStringLiteral("the volume view differs from its part of %1 (see %2/studio.png)")
                                .arg(refPath, outDir())));
        QVERIFY2(double(d.over) <= 0.05 * double(d.pixels),
                 qPrintable(QStringLiteral("the window differs from %1 (see %2/studio.png); if the change is intended: "
                                           "MVR_UPDATE_UI_REFS=1 ctest -R ui.studio.screenshot")
                                .arg(refPath, outDir())));
    }
};

MVR_UI_TEST(StudioGuiTest);
#include "StudioGuiTest.moc"
