// mvr-studio's layout (run under xvfb-run): at 800×600 and 1600×1000 no dock content is clipped
// (each dock scrolls: its content is at least its minimum size), the TF canvas gets the space
// first (its dock is the widest, its plot the largest pane after the view), shrinking and enlarging
// leaves the docks usable; geometry, dock state and recent files survive a restart through
// QSettings (in the run's temporary folder, never the user's); View ▸ Reset layout restores the
// start. Screenshots of both sizes go to out/layout-*.png and are checked by pixel rules. With a
// region selected (the docs' screenshot) at 1400×880 and 800×600 the TF editor is never laid out
// below its minimum after any event-loop round, its canvas keeps its square side and the panels
// under it scroll (src/app/studio/DockScrollArea.h).
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "MainWindow.h"
#include "UiTestUtil.h"

#include "ui/SceneDocument.h"
#include "ui/TfCanvas.h"
#include "ui/TfEditorWidget.h"
#include "ui/VolumeViewWidget.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QDockWidget>
#include <QMenu>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <memory>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {

std::unique_ptr<MainWindow> window(QSize size) {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    PhantomParams p;
    p.size = 24;
    if (!w->newPhantom(p)) qFatal("phantom: %s", qPrintable(w->lastError()));
    w->resize(size);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
    if (!QTest::qWaitFor([&] { return w->view()->hasFrame(); }, 30000)) qFatal("no first frame");
    QTest::qWait(100);
    return w;
}

// Every dock's content is at least its minimum size (what does not fit scrolls).
QString clipped(MainWindow& w) {
    for (QDockWidget* d : {w.tfDock(), w.matrixDock(), w.settingsDock()}) {
        auto* area = qobject_cast<QScrollArea*>(d->widget());
        if (!area) return d->objectName() + QStringLiteral(": not in a scroll area");
        const QWidget* c = area->widget();
        const QSize min = c->minimumSizeHint().expandedTo(c->minimumSize());
        if (c->width() < min.width() || c->height() < min.height())
            return QStringLiteral("%1: content %2×%3 below its minimum %4×%5")
                .arg(d->objectName())
                .arg(c->width())
                .arg(c->height())
                .arg(min.width())
                .arg(min.height());
    }
    return {};
}

// Share of the plot's pixels on the window's screenshot that are its white background or the
// density/regions (not the dock's grey): the plot is really shown at that size.
double plotShown(MainWindow& w, const QImage& shot) {
    ui::TfCanvas* c = w.tfEditor()->canvas();
    const QRect r = QRect(c->mapTo(&w, c->plotRect().topLeft().toPoint()), c->plotRect().size().toSize()).adjusted(2, 2, -2, -2);
    const QRect in = r.intersected(shot.rect());
    if (in.isEmpty()) return 0.0;
    std::int64_t white = 0;
    for (int y = in.top(); y <= in.bottom(); ++y)
        for (int x = in.left(); x <= in.right(); ++x) white += qGray(shot.pixel(x, y)) >= 250;
    return double(white) / double(in.width() * in.height());
}

} // namespace

class LayoutTest : public QObject {
    Q_OBJECT
private slots:
    void fitsSmallAndLargeWindows() {
        QVERIFY2(!QSettings().fileName().startsWith(QDir::homePath()), qPrintable(QSettings().fileName()));
        for (const QSize size : {QSize(800, 600), QSize(1600, 1000)}) {
            auto w = window(size);
            const QImage shot = w->grab().toImage();
            shot.save(uitest::outDir() + QStringLiteral("/layout-%1x%2.png").arg(size.width()).arg(size.height()));
            const QString clip = clipped(*w);
            QVERIFY2(clip.isEmpty(), qPrintable(clip));
            const int tf = w->tfDock()->width(), settings = w->settingsDock()->width();
            const double side = w->tfEditor()->canvas()->plotRect().width();
            const double shown = plotShown(*w, shot);
            qInfo("%d×%d: TF dock %d px, settings dock %d px, view %d px, TF plot %.0f px (%.0f %% of it white on screen)",
                  size.width(), size.height(), tf, settings, w->view()->width(), side, 100.0 * shown);
            QVERIFY2(tf >= settings, "the TF dock is narrower than the settings dock");
            QVERIFY(side >= 0.26 * size.width() || (size.width() <= 800 && side >= 200));
            QVERIFY2(shown >= 0.5, "the TF plot is not visible on the screenshot");
            // The whole plot lies inside the TF dock (not scrolled sideways out of view).
            ui::TfCanvas* c = w->tfEditor()->canvas();
            const QRect plot(c->mapTo(w.get(), c->plotRect().topLeft().toPoint()), c->plotRect().size().toSize());
            const QRect dock(w->tfDock()->mapTo(w.get(), QPoint(0, 0)), w->tfDock()->size());
            QVERIFY2(dock.contains(plot), "the TF plot is cut off by its dock");
        }
    }

    // The screenshot's case (docs/screenshots/README.md): a region selected, so the region and
    // gradient panels show below the canvas. The canvas keeps its square side (the main work
    // surface gets the space first), the editor is never laid out below its minimum (that squeezed
    // the rows under the canvas into it and cut off the last ones), no two of its widgets overlap,
    // and the last row is reached by scrolling.
    void tfCanvasGetsTheSpaceFirst() {
        for (const QSize size : {QSize(1400, 880), QSize(800, 600)}) {
            auto w = std::make_unique<MainWindow>();
            w->setDialogsEnabled(false);
            PhantomParams p;
            p.size = 24;
            QVERIFY(w->newPhantom(p));
            w->tfEditor()->canvas()->setSelectedRegion(1);
            w->resize(size);
            w->show();
            auto* area = qobject_cast<QScrollArea*>(w->tfDock()->widget());
            QVERIFY(area);
            QWidget* ed = w->tfEditor();
            ui::TfCanvas* canvas = w->tfEditor()->canvas();
            const auto squeezed = [&] {
                const QSize min = ed->minimumSizeHint();
                return ed->height() < min.height() || ed->width() < min.width();
            };
            // After every event-loop round from the window's showing until a second after the first
            // frame (frames are painted between rounds; mvr-studio --screenshot grabs after the
            // first frame): the editor is never laid out below its minimum. The old layout caught
            // up with the editor's minimum (raised in its resizeEvent as the dock takes its default
            // width) only a few rounds later, and the screenshot showed that.
            int rounds = 0;
            qint64 frameAt = -1;
            QElapsedTimer clock;
            clock.start();
            while (frameAt < 0 ? clock.elapsed() < 30000 : clock.elapsed() - frameAt < 1000) {
                QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
                ++rounds;
                if (frameAt < 0 && w->view()->hasFrame()) frameAt = clock.elapsed();
                QVERIFY2(!squeezed(), qPrintable(QStringLiteral("round %1 (%2 ms after show, first frame at %3 ms): the TF "
                                                                "editor is %4 px tall, below its minimum %5 px (its rows "
                                                                "squeezed)")
                                                     .arg(rounds)
                                                     .arg(clock.elapsed())
                                                     .arg(frameAt)
                                                     .arg(ed->height())
                                                     .arg(ed->minimumSizeHint().height())));
            }
            QVERIFY2(frameAt >= 0, "no first frame");
            QTest::qWait(100);
            w->grab().save(uitest::outDir() + QStringLiteral("/layout-tf-%1x%2.png").arg(size.width()).arg(size.height()));
            qInfo("%d×%d: TF viewport %d×%d, editor %d×%d (its minimum %d×%d), canvas %d×%d", size.width(), size.height(),
                  area->viewport()->width(), area->viewport()->height(), ed->width(), ed->height(),
                  ed->minimumSizeHint().width(), ed->minimumSizeHint().height(), canvas->width(), canvas->height());
            QVERIFY2(!squeezed(), "the TF editor is laid out below its minimum size (its bottom rows squeezed)");
            // The canvas: square at the visible width, and large.
            const int side = std::min(canvas->width(), area->viewport()->width());
            QVERIFY2(canvas->height() >= side - 10, "the TF canvas is not square at the dock's width");
            QVERIFY(canvas->height() >= (size.width() >= 1400 ? 420 : 300));
            // No two visible widgets of the editor overlap; each lies inside it.
            QList<QWidget*> kids;
            for (QObject* o : ed->children())
                if (auto* c = qobject_cast<QWidget*>(o); c && c->isVisible()) kids << c;
            for (int i = 0; i < kids.size(); ++i) {
                QVERIFY2(ed->rect().contains(kids[i]->geometry()),
                         qPrintable(QStringLiteral("%1 outside the editor").arg(kids[i]->metaObject()->className())));
                for (int j = i + 1; j < kids.size(); ++j)
                    QVERIFY2(!kids[i]->geometry().intersects(kids[j]->geometry()),
                             qPrintable(QStringLiteral("%1 (y %2, h %3) overlaps %4 (y %5, h %6)")
                                            .arg(kids[i]->metaObject()->className())
                                            .arg(kids[i]->y())
                                            .arg(kids[i]->height())
                                            .arg(kids[j]->metaObject()->className())
                                            .arg(kids[j]->y())
                                            .arg(kids[j]->height())));
            }
            // The last row is reached by scrolling to the end.
            QWidget* last = *std::max_element(kids.begin(), kids.end(), [](QWidget* a, QWidget* b) {
                return a->geometry().bottom() < b->geometry().bottom();
            });
            area->verticalScrollBar()->setValue(area->verticalScrollBar()->maximum());
            QTest::qWait(50);
            const QRect shown(last->mapTo(area->viewport(), QPoint(0, 0)), last->size());
            QVERIFY2(area->viewport()->rect().contains(QRect(0, shown.top(), 1, shown.height())),
                     "the TF editor's last row cannot be scrolled into view");
        }
    }

    void shrinkingAndEnlargingKeepsTheDocksUsable() {
        auto w = window(QSize(1600, 1000));
        w->resize(800, 600);
        QTest::qWait(150);
        QString clip = clipped(*w);
        QVERIFY2(clip.isEmpty(), qPrintable(clip));
        w->resize(1600, 1000);
        QTest::qWait(150);
        clip = clipped(*w);
        QVERIFY2(clip.isEmpty(), qPrintable(clip));
        auto* area = qobject_cast<QScrollArea*>(w->settingsDock()->widget());
        QVERIFY(area);
        qInfo("settings dock after 1600 → 800 → 1600: %d px (its content needs %d)", w->settingsDock()->width(),
              area->widget()->minimumSizeHint().width());
    }

    void layoutAndRecentFilesSurviveARestart() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString scene = dir.filePath(QStringLiteral("s.json"));
        int tfWidth = 0;
        {
            auto w = window(QSize(1200, 800));
            QVERIFY(w->saveTo(scene));
            QCOMPARE(w->recentFiles().value(0), QFileInfo(scene).absoluteFilePath());
            w->matrixDock()->hide();
            w->resizeDocks({w->tfDock()}, {300}, Qt::Horizontal);
            QTest::qWait(100);
            tfWidth = w->tfDock()->width();
            QVERIFY(w->close());
        }
        auto w = window(QSize(1200, 800));
        QVERIFY2(w->matrixDock()->isHidden(), "the dock state was not restored");
        QVERIFY(std::abs(w->tfDock()->width() - tfWidth) <= 4);
        QCOMPARE(w->recentFiles().value(0), QFileInfo(scene).absoluteFilePath());
        QVERIFY(w->recentMenu()->actions().size() >= 1);
        QVERIFY(w->recentMenu()->actions().front()->text().endsWith(QStringLiteral("s.json")));
        // Reset layout: the docks as a fresh window has them.
        w->resetLayout();
        QTest::qWait(100);
        QVERIFY(w->matrixDock()->isVisible());
        QVERIFY2(w->tfDock()->width() > tfWidth + 40, "Reset layout did not restore the TF dock's width");
        QSettings().clear();
    }
};

MVR_UI_TEST(LayoutTest);
#include "LayoutTest.moc"
