// mvr-studio tells the user what happened (run under xvfb-run): the status bar names each edit
// and its undo, a mode change, a full-data run that finished (with its time) or was cancelled;
// Help ▸ Keyboard shortcuts lists the menus' own shortcuts; About names the version.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "MainWindow.h"
#include "UiTestUtil.h"

#include "ui/FullDataProgressWidget.h"
#include "ui/SceneDocument.h"
#include "ui/VolumeViewWidget.h"

#include <QAction>
#include <QApplication>
#include <QWheelEvent>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <cmath>
#include <memory>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {
std::unique_ptr<MainWindow> window() {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    PhantomParams p;
    p.size = 16;
    if (!w->newPhantom(p)) qFatal("phantom: %s", qPrintable(w->lastError()));
    for (QDockWidget* d : w->findChildren<QDockWidget*>()) d->hide();
    w->resize(420, 360);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
    if (!QTest::qWaitFor([&] { return w->view()->hasFrame(); }, 30000)) qFatal("no first frame");
    return w;
}

QAction* menuAction(MainWindow& w, const QString& menu, const QString& text) {
    for (QAction* top : w.menuBar()->actions())
        if (top->menu() && top->text().remove(QLatin1Char('&')) == menu)
            for (QAction* a : top->menu()->actions())
                if (a->text().remove(QLatin1Char('&')).startsWith(text)) return a;
    return nullptr;
}
} // namespace

class FeedbackTest : public QObject {
    Q_OBJECT
private slots:
    void statusBarNamesEditsModesAndRuns() {
        auto w = window();
        QStatusBar* bar = w->statusBar();
        w->document()->editTf(QStringLiteral("Recolour region 1"),
                              [](TransferFunction& tf) { tf.setRegionColor(0, {0.2f, 0.4f, 0.6f, 0.5f}); });
        QCOMPARE(bar->currentMessage(), QStringLiteral("Edited: Recolour region 1"));
        w->document()->undoStack()->undo();
        QCOMPARE(bar->currentMessage(), QStringLiteral("Undone: Recolour region 1"));

        QTemporaryDir cache;
        QVERIFY(cache.isValid());
        RenderSettings s = w->document()->scene().settings;
        s.mode = RenderMode::Full;
        s.fullData.memoryBudgetMB = 1;
        s.fullData.indexCache = cache.path().toStdString();
        w->document()->setSettings(s);
        QVERIFY(bar->currentMessage().startsWith(QStringLiteral("Render mode: full — ")));
        QVERIFY(QTest::qWaitFor([&] { return w->view()->isRunning(); }, 20000));
        QVERIFY(QTest::qWaitFor([&] { return !w->view()->isRunning(); }, 120000));
        QVERIFY2(bar->currentMessage().startsWith(QStringLiteral("Full-data run finished in ")) &&
                     bar->currentMessage().endsWith(QStringLiteral(" s")),
                 qPrintable(bar->currentMessage()));
        // A new run (another camera), cancelled from the status bar.
        w->view()->resetCamera();
        TrackballCamera tb(w->document()->scene().effectiveCamera());
        tb.rotate(30, 10);
        w->document()->setCamera(tb.camera());
        QVERIFY(QTest::qWaitFor([&] { return w->view()->isRunning() && w->view()->stepCount() > 0; }, 20000));
        w->runProgress()->findChild<QPushButton*>()->click();
        QVERIFY(!w->view()->isRunning());
        QVERIFY2(bar->currentMessage().startsWith(QStringLiteral("Full-data run cancelled after ")),
                 qPrintable(bar->currentMessage()));
    }

    // Finer wheel zoom (issue 20 item 8): a notch moves the camera 8 % of its distance closer,
    // five notches about a third (the linear zoom before: 12 voxels a notch, 5 filled the view).
    void wheelZoomIsFine() {
        auto w = window();
        ui::VolumeViewWidget* v = w->view();
        const double d0 = v->trackball().distance();
        const QPoint c = v->rect().center();
        QWheelEvent one(QPointF(c), v->mapToGlobal(QPointF(c)), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                        Qt::NoScrollPhase, false);
        QApplication::sendEvent(v, &one);
        const double d1 = v->trackball().distance();
        QVERIFY2(std::abs(d1 / d0 - 0.92) < 1e-9, qPrintable(QString::number(d1 / d0)));
        for (int i = 0; i < 4; ++i) {
            QWheelEvent e(QPointF(c), v->mapToGlobal(QPointF(c)), QPoint(), QPoint(0, 120), Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(v, &e);
        }
        QVERIFY(std::abs(v->trackball().distance() / d0 - std::pow(0.92, 5)) < 1e-9);
        // The scene's camera follows (what is rendered and saved).
        QVERIFY(std::abs(glm::length(w->document()->scene().effectiveCamera().eye -
                                     w->document()->scene().effectiveCamera().target) -
                         v->trackball().distance()) < 1e-6);
    }

    void helpListsShortcutsAndVersion() {
        auto w = window();
        QAction* keys = menuAction(*w, QStringLiteral("Help"), QStringLiteral("Keyboard shortcuts"));
        QVERIFY(keys);
        keys->trigger();
        const QString text = w->lastInfo();
        // Every menu shortcut is listed (the list is made from the menus).
        for (QAction* top : w->menuBar()->actions())
            for (QAction* a : top->menu()->actions())
                for (const QKeySequence& k : a->shortcuts())
                    QVERIFY2(text.contains(k.toString(QKeySequence::NativeText).toHtmlEscaped()),
                             qPrintable(k.toString()));
        QVERIFY(text.contains(QStringLiteral("Ctrl+O")));
        QVERIFY(text.contains(QStringLiteral("rotate")));
        QAction* about = menuAction(*w, QStringLiteral("Help"), QStringLiteral("About"));
        QVERIFY(about);
        about->trigger();
        QVERIFY2(w->lastInfo().contains(QStringLiteral("mvr-studio " MVR_TEST_VERSION)), qPrintable(w->lastInfo()));
    }
};

MVR_UI_TEST(FeedbackTest);
#include "FeedbackTest.moc"
