// mvr-studio: the standalone Qt application.
//   mvr-studio [scene.json] [--phantom N[,D]] [--geometry WxH] [--mode M] [--select-region I]
//              [--rotate DX,DY] [--screenshot out.png [--screenshot-at F]]
// --screenshot renders the first frame (in the full-data modes: waits until the progressive run
// has done the fraction F, default 1 = the final image), saves a picture of the whole window and
// exits (used for docs/screenshots; exits 1 if the frame did not render).
#include "MainWindow.h"

#include "ui/SceneDocument.h"
#include "ui/SettingsPanel.h"
#include "ui/TfCanvas.h"
#include "ui/TfEditorWidget.h"
#include "ui/VolumeViewWidget.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QPixmap>
#include <QStyleFactory>
#include <QThread>

#include <cstdio>

int main(int argc, char** argv) {
    // Before the application exists: the view and the window compositing it share this format.
    mvr::ui::VolumeViewWidget::setDefaultSurfaceFormat();
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("mvr-studio"));
    QApplication::setOrganizationName(QStringLiteral("mvr"));
    QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));

    QCommandLineParser cli;
    cli.setApplicationDescription(QStringLiteral("Multivariate volume rendering with embedding-painted transfer functions"));
    cli.addHelpOption();
    cli.addPositionalArgument(QStringLiteral("scene"), QStringLiteral("scene JSON to open"), QStringLiteral("[scene.json]"));
    QCommandLineOption phantom(QStringLiteral("phantom"), QStringLiteral("generate the phantom N³ with D values"),
                               QStringLiteral("N[,D]"));
    QCommandLineOption geometry(QStringLiteral("geometry"), QStringLiteral("window size"), QStringLiteral("WxH"));
    QCommandLineOption mode(QStringLiteral("mode"), QStringLiteral("initial render mode"), QStringLiteral("mode"));
    QCommandLineOption select(QStringLiteral("select-region"), QStringLiteral("select TF region I (1-based)"),
                              QStringLiteral("I"));
    QCommandLineOption rotate(QStringLiteral("rotate"), QStringLiteral("rotate the camera by a left drag of DX,DY pixels"),
                              QStringLiteral("DX,DY"));
    QCommandLineOption shot(QStringLiteral("screenshot"), QStringLiteral("save a picture of the window and exit"),
                            QStringLiteral("file.png"));
    QCommandLineOption shotAt(QStringLiteral("screenshot-at"),
                              QStringLiteral("full-data modes: take the screenshot once this fraction of the run is done"),
                              QStringLiteral("F"), QStringLiteral("1"));
    cli.addOptions({phantom, geometry, mode, select, rotate, shot, shotAt});
    cli.process(app);

    mvr::studio::MainWindow w;
    const bool screenshot = cli.isSet(shot);
    if (screenshot) w.setDialogsEnabled(false);
    if (cli.isSet(geometry)) {
        const QStringList wh = cli.value(geometry).split(QLatin1Char('x'));
        if (wh.size() == 2) w.resize(wh[0].toInt(), wh[1].toInt());
    } else {
        w.resize(1400, 900);
    }
    if (screenshot) w.resetLayout(); // pictures for the docs do not depend on the user's saved layout
    if (!cli.positionalArguments().isEmpty()) {
        w.openScene(cli.positionalArguments().front());
    } else if (cli.isSet(phantom)) {
        const QStringList nd = cli.value(phantom).split(QLatin1Char(','));
        mvr::PhantomParams p;
        p.size = nd.value(0).toInt();
        if (nd.size() > 1) p.dims = nd[1].toInt();
        if (p.size < 4 || p.dims < 1) {
            std::fprintf(stderr, "mvr-studio: --phantom expects N[,D] with N ≥ 4, D ≥ 1\n");
            return 2;
        }
        w.newPhantom(p);
    }
    if (cli.isSet(mode)) {
        const auto m = mvr::parseRenderMode(cli.value(mode).toStdString());
        if (!m) {
            std::fprintf(stderr, "mvr-studio: --mode expects one of %s\n", mvr::renderModeChoices().c_str());
            return 2;
        }
        mvr::RenderSettings s = w.document()->scene().settings;
        s.mode = *m;
        try {
            w.document()->setSettings(s);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "mvr-studio: %s\n", e.what());
            return 2;
        }
    }
    if (cli.isSet(rotate) && w.document()->hasData()) {
        const QStringList d = cli.value(rotate).split(QLatin1Char(','));
        mvr::TrackballCamera tb(w.document()->scene().effectiveCamera());
        tb.rotate(d.value(0).toDouble(), d.value(1).toDouble());
        w.document()->setCamera(tb.camera());
    }
    if (cli.isSet(select)) w.tfEditor()->canvas()->setSelectedRegion(cli.value(select).toInt() - 1);
    w.show();
    if (!screenshot) return QApplication::exec();

    QElapsedTimer t;
    t.start();
    while (!w.view()->hasFrame() && w.view()->errorText().isEmpty() && t.elapsed() < 30000) {
        QApplication::processEvents(QEventLoop::AllEvents, 50);
        QThread::msleep(10);
    }
    const double at = cli.value(shotAt).toDouble();
    while (w.view()->isRunning() && w.view()->progress() < at && t.elapsed() < 600000) {
        QApplication::processEvents(QEventLoop::AllEvents, 50);
        QThread::msleep(1);
    }
    QApplication::processEvents();
    const bool ok = w.view()->hasFrame();
    if (!ok) std::fprintf(stderr, "mvr-studio: no frame rendered: %s\n", qPrintable(w.view()->errorText()));
    if (!w.grab().save(cli.value(shot))) {
        std::fprintf(stderr, "mvr-studio: cannot write %s\n", qPrintable(cli.value(shot)));
        return 1;
    }
    return ok ? 0 : 1;
}
