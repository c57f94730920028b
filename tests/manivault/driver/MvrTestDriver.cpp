// The `manivault` test cases (MVR_MV_TEST): see tests/manivault/README.md.
// glad (through StudioTestUtil.h's render headers) before any Qt GL header.
#include "../../ui/StudioTestUtil.h"

#include "MvrTestDriver.h"

#include "core/Phantom.h"
#include "core/RenderMode.h"
#include "core/Scene.h"

#include <Application.h>
#include <ApplicationStartupTask.h>
#include <AbstractProjectManager.h>
#include <CoreInterface.h>
#include <PointData/PointData.h>

#include <nlohmann/json.hpp>

#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QMainWindow>
#include <QMetaObject>
#include <QTimer>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace mvr::mvtest {

using namespace mv;

namespace {

constexpr int kSize = 16, kDims = 4, kW = 160, kH = 120;

int failures = 0;

void say(const QString& s) {
    std::fprintf(stdout, "[mvr-test] %s\n", qPrintable(s));
    std::fflush(stdout);
}

void check(bool ok, const QString& what) {
    say(QString(ok ? "PASS " : "FAIL ") + what);
    if (!ok) ++failures;
}

[[noreturn]] void finish() {
    say(failures ? QString("%1 check(s) failed").arg(failures) : QString("all checks passed"));
    std::fflush(nullptr);
    std::_Exit(failures ? 1 : 0); // Studio's own shutdown is not what is tested (and may ask to save)
}

// Spins the event loop until `pred` or the deadline; no fixed sleeps.
bool waitFor(const std::function<bool()>& pred, int ms) {
    QDeadlineTimer deadline(ms);
    while (!pred()) {
        if (deadline.hasExpired()) return false;
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    }
    return true;
}

QString outDir() {
    const QString d = qEnvironmentVariable("MVR_MV_OUT", QDir::tempPath() + "/mvr-manivault-test");
    QDir().mkpath(d);
    return d;
}

template <typename R> R call(QObject* o, const char* method) {
    R r{};
    if (!QMetaObject::invokeMethod(o, method, Qt::DirectConnection, QReturnArgument<R>(QMetaType::fromType<R>().name(), r)))
        say(QString("cannot call %1").arg(method));
    return r;
}
template <typename R, typename... A> R call(QObject* o, const char* method, A... args) {
    R r{};
    if (!QMetaObject::invokeMethod(o, method, Qt::DirectConnection, QReturnArgument<R>(QMetaType::fromType<R>().name(), r), args...))
        say(QString("cannot call %1").arg(method));
    return r;
}

struct Data {
    Phantom phantom;
    Dataset<Points> volume, embedding;
};

Dataset<Points> makeVolume(const QString& name, std::vector<float> values, int dims, VolumeSize grid, bool props = true) {
    Dataset<Points> v = mv::data().createDataset<Points>("Points", name);
    const std::size_t n = values.size() / std::size_t(dims);
    v->setData(std::move(values), std::size_t(dims));
    std::vector<QString> names;
    for (int k = 0; k < dims; ++k) names.push_back(QString("ch%1").arg(k));
    v->setDimensionNames(names);
    if (props) {
        v->setProperty("xDim", grid.x);
        v->setProperty("yDim", grid.y);
        v->setProperty("zDim", grid.z);
    }
    (void)n;
    mv::events().notifyDatasetDataChanged(v);
    return v;
}

Dataset<Points> makeEmbedding(const QString& name, const Dataset<Points>& of, std::vector<float> xy) {
    Dataset<Points> e = mv::data().createDerivedDataset<Points>(name, of, of);
    e->setData(std::move(xy), 2);
    mv::events().notifyDatasetDataChanged(e);
    return e;
}

Data makeData() {
    Data d;
    PhantomParams p;
    p.size = kSize;
    p.dims = kDims;
    d.phantom = makePhantom(p);
    d.volume = makeVolume("phantom", d.phantom.volume.values(), kDims, d.phantom.volume.size());
    d.embedding = makeEmbedding("phantom embedding", d.volume, d.phantom.embedding.raw());
    return d;
}

// The scene the view should show: the phantom's data as the datasets hold it (every voxel has an
// embedding point, so nothing is masked) with the view's own TF, settings and camera.
Scene referenceScene(const Data& d, QObject* view) {
    Scene s = sceneFromJson(nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString()), "<view>");
    const Volume& pv = d.phantom.volume;
    auto vol = std::make_shared<Volume>(pv.size(), pv.dims(), pv.values(), "reference");
    s.volume = vol;
    s.embedding = std::make_shared<Embedding>(d.phantom.embedding.raw(), "reference");
    return s;
}

QObject* openView(const Datasets& ds) {
    plugin::ViewPlugin* v = mv::plugins().requestViewPlugin("mvr Volume View", nullptr, gui::DockAreaFlag::Right, ds);
    if (!v) return nullptr;
    v->loadData(ds); // what the data hierarchy's trigger action does (v1.2 does not pass them on)
    QMetaObject::invokeMethod(v, "setViewSize", Qt::DirectConnection, Q_ARG(int, kW), Q_ARG(int, kH));
    return v;
}

bool waitShown(QObject* view) {
    return waitFor(
        [&] {
            return call<QString>(view, "dataError").isEmpty() && call<int>(view, "renderAttempts") > 0 &&
                   call<bool>(view, "hasFrame");
        },
        30000);
}

int distinctColours(const QImage& img) {
    std::set<QRgb> c;
    for (int y = 0; y < img.height(); y += 3)
        for (int x = 0; x < img.width(); x += 3) c.insert(img.pixel(x, y));
    return int(c.size());
}

// Grabs the view and compares it with a headless render of `ref` (≤ 2/255 on ≥ 99.9 % of pixels).
bool compareWithHeadless(QObject* view, const Scene& ref, const QString& name) {
    const QImage frame = call<QImage>(view, "grabView");
    const QString err = call<QString>(view, "viewError");
    if (!err.isEmpty()) {
        check(false, name + ": the view reports " + err);
        return false;
    }
    std::string error;
    const io::Image8 img = uitest::headlessRender(ref, ref.effectiveCamera(), frame.width(), frame.height(), error);
    if (!error.empty()) {
        check(false, name + ": headless render failed: " + QString::fromStdString(error));
        return false;
    }
    const QImage refImage = uitest::toQImage(img);
    frame.save(outDir() + "/" + name + ".png");
    refImage.save(outDir() + "/" + name + "-headless.png");
    const uitest::Diff d = uitest::compare(frame, refImage, 2);
    const bool ok = frame.size() == QSize(kW, kH) && d.pixels > 0 && double(d.over) <= 0.001 * double(d.pixels);
    check(ok, QString("%1: %2x%3, %4 of %5 pixels over 2/255 (max %6)")
                  .arg(name)
                  .arg(frame.width())
                  .arg(frame.height())
                  .arg(d.over)
                  .arg(d.pixels)
                  .arg(d.maxDiff));
    check(distinctColours(frame) > 4, name + ": not a blank image");
    return ok;
}

// With MVR_MV_BREAK=1 the reference is deliberately wrong (the test must then fail).
void maybeBreak(Scene& ref) {
    if (qEnvironmentVariable("MVR_MV_BREAK") == "1" && ref.tf.regionCount() > 0)
        ref.tf.setRegionColor(0, {0.f, 1.f, 1.f, 1.f});
}

QObject* openPhantomView(Data& d) {
    QObject* view = openView({d.volume, d.embedding});
    check(view != nullptr, "the mvr Volume View opens on volume + embedding");
    if (!view) finish();
    const bool shown = waitShown(view);
    check(shown, "the view shows the datasets" + (shown ? QString() : " (" + call<QString>(view, "dataError") + ")"));
    // The phantom's TF and camera, as a user's scene would bring them.
    const QString err = call<QString>(view, "applySceneJson",
                                      Q_ARG(QString, QString::fromStdString(sceneToJson(makePhantomScene(d.phantom)).dump())));
    check(err.isEmpty(), "the phantom's TF and camera apply (" + err + ")");
    return view;
}

void caseModes() {
    Data d = makeData();
    QObject* view = openPhantomView(d);
    const char* modes[] = {"nn", "preclass", "embedded", "mip", "material-nn", "material-embedded", "material-mc"};
    for (const char* m : modes) {
        const QString e = call<QString>(view, "setSetting", Q_ARG(QString, "mode"), Q_ARG(QString, QString(m)));
        check(e.isEmpty(), QString("mode %1 through the generated action (%2)").arg(m, e));
        Scene ref = referenceScene(d, view);
        check(renderModeName(ref.settings.mode) == m, QString("the scene's mode is %1").arg(m));
        maybeBreak(ref);
        compareWithHeadless(view, ref, QString("mode-%1").arg(m));
    }
}

void caseTfEdit() {
    Data d = makeData();
    QObject* view = openPhantomView(d);
    call<QString>(view, "setSetting", Q_ARG(QString, "mode"), Q_ARG(QString, QString("embedded")));
    const QImage before = call<QImage>(view, "grabView");
    // An edit through the generated actions: the background colour and a clip box.
    QString e = call<QString>(view, "setSetting", Q_ARG(QString, "background"), Q_ARG(QString, QString("[0.2, 0.3, 0.4, 1]")));
    check(e.isEmpty(), "background through its ColorAction (" + e + ")");
    e = call<QString>(view, "setSetting", Q_ARG(QString, "clip_max"), Q_ARG(QString, QString("[0.6, 1, 1]")));
    check(e.isEmpty(), "clip_max through its three DecimalActions (" + e + ")");
    Scene ref = referenceScene(d, view);
    check(std::abs(ref.settings.clipMax.x - 0.6) < 1e-6, "the scene's clip_max.x is 0.6");
    maybeBreak(ref);
    const bool same = compareWithHeadless(view, ref, "after-edit");
    const QImage after = call<QImage>(view, "grabView");
    check(same && uitest::compare(before, after, 2).over > 100, "the edit changed the image as the headless render does");
    // A TF edit (scene JSON: a region recoloured) re-renders like the headless render.
    nlohmann::json j = nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString());
    Scene s = sceneFromJson(j, "<view>");
    s.tf.setRegionColor(0, {1.f, 0.f, 0.f, 0.8f});
    e = call<QString>(view, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "a TF edit applies (" + e + ")");
    Scene ref2 = referenceScene(d, view);
    maybeBreak(ref2);
    compareWithHeadless(view, ref2, "after-tf-edit");
    // An invalid combination is refused with mvr's message, the scene unchanged.
    e = call<QString>(view, "setSetting", Q_ARG(QString, "clip_min"), Q_ARG(QString, QString("[0.9, 0, 0]")));
    check(e.contains("clip"), "clip_min > clip_max is refused with mvr's message (" + e + ")");
    check(std::abs(referenceScene(d, view).settings.clipMin.x) < 1e-9, "the refused edit left the scene unchanged");
}

void caseBadData() {
    Data d = makeData();
    struct Bad {
        QString name;
        Datasets ds;
        QString expect;
    };
    std::vector<float> vals = d.phantom.volume.values();
    // N ≠ W·H·Z: one slice fewer than the grid says.
    std::vector<float> fewer(vals.begin(), vals.end() - std::ptrdiff_t(kSize * kSize * kDims));
    Dataset<Points> shortVol = makeVolume("short", fewer, kDims, d.phantom.volume.size());
    Dataset<Points> shortEmb = makeEmbedding("short emb", shortVol,
                                             std::vector<float>(std::size_t(kSize * kSize * (kSize - 1) * 2), 0.5f));
    // No grid properties at all.
    Dataset<Points> noGrid = makeVolume("no grid", vals, kDims, {}, false);
    Dataset<Points> noGridEmb = makeEmbedding("no grid emb", noGrid, d.phantom.embedding.raw());
    // A 3-D "embedding".
    std::vector<float> xyz(std::size_t(kSize * kSize * kSize * 3), 0.25f);
    Dataset<Points> emb3 = mv::data().createDerivedDataset<Points>("3-D", d.volume, d.volume);
    emb3->setData(std::move(xyz), 3);
    // An embedding of another dataset (same size).
    Dataset<Points> other = makeVolume("other", vals, kDims, d.phantom.volume.size());
    Dataset<Points> otherEmb = makeEmbedding("other emb", other, d.phantom.embedding.raw());
    // NaN values in the volume.
    std::vector<float> nanVals = vals;
    nanVals[37] = std::nanf("");
    Dataset<Points> nanVol = makeVolume("nan", nanVals, kDims, d.phantom.volume.size());
    Dataset<Points> nanEmb = makeEmbedding("nan emb", nanVol, d.phantom.embedding.raw());

    const std::vector<Bad> cases = {
        {"N != W*H*Z", {shortVol, shortEmb}, "W·H·Z"},
        {"no xDim/yDim/zDim", {noGrid, noGridEmb}, "xDim"},
        {"3-D embedding", {d.volume, emb3}, "2 dimensions per point"},
        {"embedding of another dataset", {d.volume, otherEmb}, "embedding of"},
        {"NaN values", {nanVol, nanEmb}, "NaN"},
    };
    for (const Bad& b : cases) {
        QObject* view = openView(b.ds);
        check(view != nullptr, b.name + ": the view opens");
        if (!view) continue;
        // The view starts with "Pick a volume …" until its datasets are read.
        const bool got = waitFor(
            [&] {
                const QString e = call<QString>(view, "dataError");
                return !e.isEmpty() && !e.startsWith("Pick a volume");
            },
            20000);
        const QString msg = call<QString>(view, "dataError");
        check(got && msg.contains(b.expect), b.name + ": message \"" + msg + "\"");
    }
    // Studio keeps running: a good pair still renders in a new view.
    QObject* view = openView({d.volume, d.embedding});
    check(view && waitShown(view), "after the bad data a good pair still renders");
}

void run() {
    const QString which = qEnvironmentVariable("MVR_MV_TEST");
    say("case " + which);
    // Views live in a project: a blank one, unless Studio opened one (-p).
    if (!mv::projects().hasProject()) mv::projects().newBlankProject();
    check(waitFor([] { return mv::projects().hasProject(); }, 20000), "Studio has a project");
    if (which == "modes") caseModes();
    else if (which == "tf-edit") caseTfEdit();
    else if (which == "bad-data") caseBadData();
    else check(false, "unknown case " + which);
    finish();
}

} // namespace

void MvrTestDriverFactory::initialize() {
    ViewPluginFactory::initialize();
    if (qEnvironmentVariableIsEmpty("MVR_MV_TEST")) return; // an ordinary Studio start: do nothing
    // A hang fails instead of blocking: the whole case has this long.
    const int limit = qEnvironmentVariableIntValue("MVR_MV_TIMEOUT_S") > 0 ? qEnvironmentVariableIntValue("MVR_MV_TIMEOUT_S") : 120;
    auto* watchdog = new QTimer(this);
    watchdog->setSingleShot(true);
    connect(watchdog, &QTimer::timeout, this, [limit] {
        say(QString("FAIL timed out after %1 s").arg(limit));
        std::fflush(nullptr);
        std::_Exit(3);
    });
    watchdog->start(limit * 1000);
    // Start once Studio's core is initialised and its main window is shown.
    auto* poll = new QTimer(this);
    connect(poll, &QTimer::timeout, this, [poll] {
        if (!mv::core() || !mv::core()->isInitialized()) return;
        QMainWindow* w = Application::getMainWindow();
        if (!w || !w->isVisible()) return;
        if (!Application::current()->getStartupTask().isFinished()) return;
        poll->stop();
        QTimer::singleShot(0, [] { run(); });
    });
    poll->start(100);
}

QIcon MvrTestDriverFactory::getIcon(const QColor& color) const {
    return Application::getIconFont("FontAwesome").getIcon("vial", color);
}

} // namespace mvr::mvtest
