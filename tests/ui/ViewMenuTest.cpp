// mvr-studio's framing (docs/decisions.md K1): a scene without a camera is fitted to the view's own
// aspect — in a view taller than wide nothing is cut off at the sides — and refitted while the view
// is resized, without marking the document dirty; View ▸ View from and View ▸ Fit volume give the
// fitted presets. Checked on the framebuffer (non-background pixels) and on the document's camera.
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"
#include "MainWindow.h"
#include "UiTestUtil.h"
#include "ui/SceneDocument.h"
#include "ui/VolumeViewWidget.h"

#include <QAction>
#include <QDockWidget>
#include <QImage>
#include <QTest>

#include <glm/geometric.hpp>

#include <memory>

using namespace mvr;
using mvr::studio::MainWindow;

namespace {

struct Extent {
    int x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
    bool touchesBorder = false;
};

// Pixels that are not the (black) background.
Extent drawnExtent(const QImage& img) {
    Extent e;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            if ((img.pixel(x, y) & 0xffffff) == 0) continue;
            e.x0 = std::min(e.x0, x), e.x1 = std::max(e.x1, x), e.y0 = std::min(e.y0, y), e.y1 = std::max(e.y1, y);
            if (x == 0 || y == 0 || x == img.width() - 1 || y == img.height() - 1) e.touchesBorder = true;
        }
    return e;
}

bool waitForFrameAfter(ui::VolumeViewWidget* v, int renders) {
    return QTest::qWaitFor([&] { return v->renderCount() > renders && v->hasFrame(); }, 30000);
}

} // namespace

class ViewMenuTest : public QObject {
    Q_OBJECT
private slots:
    void tallViewIsFittedAndPresetsWork() {
        auto w = std::make_unique<MainWindow>();
        w->setDialogsEnabled(false);
        PhantomParams p;
        p.size = 20;
        QVERIFY(w->newPhantom(p)); // no camera: the default framing
        for (QDockWidget* d : w->findChildren<QDockWidget*>()) d->hide();
        w->resize(220, 460); // the view is about twice as tall as wide
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ui::VolumeViewWidget* view = w->view();
        QVERIFY(waitForFrameAfter(view, 0));
        QTest::qWait(100);
        ui::SceneDocument* doc = w->document();
        const double aspect = double(view->width()) / view->height();
        QVERIFY2(aspect < 0.7, qPrintable(QString::number(aspect)));
        QVERIFY(doc->cameraIsFraming() && !doc->isDirty());
        const Camera want = Camera::framing(*doc->scene().volume, aspect);
        QVERIFY(glm::length(doc->scene().camera->eye - want.eye) < 1e-9);

        const QImage frame = view->grabFramebuffer();
        const Extent e = drawnExtent(frame);
        qInfo("view %dx%d: the phantom spans x %d..%d, y %d..%d", frame.width(), frame.height(), e.x0, e.x1, e.y0, e.y1);
        QVERIFY2(e.x1 >= 0 && !e.touchesBorder, "the phantom is cut off by the view's border");
        QVERIFY(e.x1 - e.x0 + 1 >= 0.7 * frame.width());

        // A resize refits while the camera is the framing.
        int renders = view->renderCount();
        w->resize(460, 220);
        QVERIFY(waitForFrameAfter(view, renders));
        QTest::qWait(100);
        const double wide = double(view->width()) / view->height();
        QVERIFY(wide > 1.4);
        QVERIFY(glm::length(doc->scene().camera->eye - Camera::framing(*doc->scene().volume, wide).eye) < 1e-9);
        QVERIFY(!doc->isDirty());

        // View ▸ View from ▸ +x: looking along −x, fitted.
        auto* plusX = w->findChild<QAction*>(QStringLiteral("view-+x"));
        QVERIFY(plusX);
        renders = view->renderCount();
        plusX->trigger();
        QVERIFY(waitForFrameAfter(view, renders));
        const Camera c = *doc->scene().camera;
        QVERIFY(glm::dot(glm::normalize(c.eye - c.target), glm::dvec3(1, 0, 0)) > 1.0 - 1e-9);
        QVERIFY(!doc->cameraIsFraming() && doc->isDirty()); // a user's choice from here on
        const Extent ex = drawnExtent(view->grabFramebuffer());
        QVERIFY2(ex.x1 >= 0 && !ex.touchesBorder, "the +x view cuts the phantom off");

        // Fit volume brings a camera moved far away back to the fitted distance, same direction.
        Camera far = c;
        far.eye = c.target + 5.0 * (c.eye - c.target);
        doc->setCamera(far);
        view->fitCamera();
        const Camera fitted = *doc->scene().camera;
        QVERIFY(glm::length(fitted.eye - c.eye) < 1e-6);
        // A later resize does not refit a camera the user chose.
        w->resize(300, 300);
        QTest::qWait(200);
        QVERIFY(glm::length(doc->scene().camera->eye - fitted.eye) < 1e-9);
    }
};

MVR_UI_TEST(ViewMenuTest);
#include "ViewMenuTest.moc"
