// Volume ▸ Load region… in mvr-studio's window (xvfb, GL): the phantom opened at level 4, a
// region loaded at level 1 through the menu's dialog. (e) The view's frame of the region is not
// blank and differs from the overview's; the title names the region and level; Back to overview
// shows the overview's frame again (the same image, camera restored) with the same TF.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"
#include "MainWindow.h"
#include "RegionTestUtil.h"
#include "UiTestUtil.h"
#include "ui/RegionOfInterestDialog.h"
#include "ui/RegionOfInterestLoader.h"
#include "ui/SceneDocument.h"
#include "ui/VolumeViewWidget.h"

#include <QAction>
#include <QApplication>
#include <QImage>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <memory>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {

bool waitForFrameAfter(ui::VolumeViewWidget* v, int renders) {
    return QTest::qWaitFor([&] { return v->renderCount() > renders && v->hasFrame(); }, 30000);
}

double drawnFraction(const QImage& img) {
    std::int64_t n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) n += (img.pixel(x, y) & 0xffffff) != 0;
    return double(n) / (double(img.width()) * img.height());
}

} // namespace

class RegionOfInterestStudioTest : public QObject {
    Q_OBJECT
private slots:
    void regionRendersAndOverviewReturns() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const uitest::RegionScenes files = uitest::writeRegionScenes(dir.path(), 64, 4, 4);
        auto w = std::make_unique<MainWindow>();
        w->setDialogsEnabled(false);
        w->resize(900, 700);
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QVERIFY(w->openScene(files.coarse));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForFrameAfter(view, 0));
        QTest::qWait(100);
        const QImage overview = view->grabFramebuffer();
        const TransferFunction tf = w->document()->tf();
        QVERIFY(!w->windowTitle().contains(QStringLiteral("region")) || w->windowTitle().contains(QStringLiteral("level 4")));

        // Volume ▸ Load region…: the dialog, a box in the phantom's middle at level 1, Load.
        auto* action = w->findChild<QAction*>(QStringLiteral("load-region"));
        QVERIFY(action);
        auto* back = w->findChild<QAction*>(QStringLiteral("back-to-overview"));
        QVERIFY(back && !back->isEnabled());
        bool sawDialog = false;
        QTimer::singleShot(0, this, [&] {
            auto* dlg = qobject_cast<ui::RegionOfInterestDialog*>(QApplication::activeModalWidget());
            if (!dlg) return;
            sawDialog = true;
            dlg->setBox({16, 16, 16}, {48, 48, 48});
            dlg->setLevel(1);
            dlg->grab().save(uitest::outDir() + QStringLiteral("/region-dialog.png"));
            QTest::mouseClick(dlg->loadButton(), Qt::LeftButton); // exec returns when the region is shown
        });
        int renders = view->renderCount();
        action->trigger();
        QVERIFY(sawDialog);
        QVERIFY(QTest::qWaitFor([&] { return w->regionLoader()->runningReads() == 0 && !w->regionLoader()->busy(); }, 30000));
        QCOMPARE(w->document()->scene().volume->size(), (VolumeSize{32, 32, 32}));
        QVERIFY(waitForFrameAfter(view, renders));
        QTest::qWait(100);
        const QImage region = view->grabFramebuffer();
        region.save(uitest::outDir() + QStringLiteral("/region.png"));
        overview.save(uitest::outDir() + QStringLiteral("/region-overview.png"));
        const double drawn = drawnFraction(region);
        const uitest::Diff d = uitest::compare(region, overview, 16);
        qInfo("region frame: %.1f %% drawn; %.1f %% of the pixels differ from the overview's by > 16/255", 100 * drawn,
              100.0 * double(d.over) / double(d.pixels));
        QVERIFY2(drawn > 0.05, "the region's frame is blank");
        QVERIFY2(d.over > d.pixels / 20, "the region's frame looks like the overview's");
        QVERIFY(w->document()->tf() == tf);
        QVERIFY2(w->windowTitle().contains(QStringLiteral("region 16:48,16:48,16:48 at level 1")), qPrintable(w->windowTitle()));
        QVERIFY(back->isEnabled());

        // Back to overview: the overview's frame again, the TF unchanged.
        renders = view->renderCount();
        back->trigger();
        QVERIFY(waitForFrameAfter(view, renders));
        QTest::qWait(100);
        const uitest::Diff same = uitest::compare(view->grabFramebuffer(), overview, 2);
        QVERIFY2(same.over <= same.pixels / 1000, qPrintable(QString::number(same.over)));
        QCOMPARE(w->document()->scene().region.downsample, 4);
        QVERIFY(w->document()->tf() == tf);
        QVERIFY(!back->isEnabled());
    }
};

MVR_UI_TEST(RegionOfInterestStudioTest);
#include "RegionOfInterestStudioTest.moc"
