// The `manivault` test cases (MVR_MV_TEST): see tests/manivault/README.md.
// glad (through StudioTestUtil.h's render headers) before any Qt GL header.
#include "../../ui/StudioTestUtil.h"

#include "MvrTestDriver.h"

#include "core/Phantom.h"
#include "core/RenderMode.h"
#include "core/Scene.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"

#include <Application.h>
#include <AnalysisPlugin.h>
#include <ApplicationStartupTask.h>
#include <Task.h>
#include <AbstractProjectManager.h>
#include <CoreInterface.h>
#include <PointData/PointData.h>
#include <actions/IntegralAction.h>
#include <actions/OptionAction.h>
#include <actions/ToggleAction.h>
#include <actions/TriggerAction.h>

#include <nlohmann/json.hpp>

#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMouseEvent>
#include <QPixmap>
#include <QSplitter>
#include <QMainWindow>
#include <QApplication>
#include <QMessageBox>
#include <QMetaObject>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numeric>
#include <type_traits>
#include <map>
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

// The same with other data: `xy` one embedding point per voxel, `mask` 1 = background (empty = none).
Scene referenceSceneWith(const Data& d, QObject* view, std::vector<float> xy, std::vector<std::uint8_t> mask) {
    Scene s = referenceScene(d, view);
    auto vol = std::make_shared<Volume>(d.phantom.volume.size(), d.phantom.volume.dims(), d.phantom.volume.values(),
                                        "reference");
    if (!mask.empty()) vol->setMask(std::move(mask), "reference");
    s.volume = vol;
    s.embedding = std::make_shared<Embedding>(std::move(xy), "reference");
    return s;
}

// One of the view's actions (they are its children; the driver links ManiVault's action types).
template <typename A> A* findAction(QObject* view, const QString& text) {
    for (A* a : view->findChildren<A*>())
        if (a->text() == text) return a;
    say("no action \"" + text + "\" in the view");
    return nullptr;
}

std::vector<std::uint32_t> sorted(std::vector<std::uint32_t> v) {
    std::sort(v.begin(), v.end());
    return v;
}

// Voxels the headless classification assigns to region r: material r+1 at their normalised
// embedding position (TransferFunction::materialAt), unmasked.
std::vector<std::uint32_t> voxelsOfRegion(const Scene& s, int r) {
    std::vector<std::uint32_t> out;
    for (std::int64_t v = 0; v < s.volume->voxelCount(); ++v)
        if (!s.volume->masked(v) && s.tf.materialAt(s.embedding->normalized(v)) == r + 1) out.push_back(std::uint32_t(v));
    return out;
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
    const char* modes[] = {"nn", "preclass", "embedded", "mip", "material-nn", "material-embedded", "material-mc",
                           "material-surfacenets"};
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


// ---- projects: phase 1 saves, phase 2 (Studio started with -p) opens and compares ----

QString projectFile() { return qEnvironmentVariable("MVR_MV_PROJECT", outDir() + "/phantom.mv"); }
QString projectSide(const QString& suffix) {
    const QFileInfo f(projectFile());
    return f.absolutePath() + "/" + f.completeBaseName() + suffix;
}

void caseProjectSave() {
    Data d = makeData();
    QObject* view = openPhantomView(d);
    // A state that differs from every default: mode, a setting, an edited region, a moved camera.
    QString e = call<QString>(view, "setSetting", Q_ARG(QString, "mode"), Q_ARG(QString, QString("material-embedded")));
    check(e.isEmpty(), "mode material-embedded (" + e + ")");
    e = call<QString>(view, "setSetting", Q_ARG(QString, "background"), Q_ARG(QString, QString("[0.1, 0.15, 0.2, 1]")));
    check(e.isEmpty(), "background (" + e + ")");
    Scene s = sceneFromJson(nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString()), "<view>");
    Camera c = s.effectiveCamera();
    c.eye += glm::dvec3(12.0, 7.0, -4.0);
    s.camera = c;
    s.tf.setRegionColor(0, {0.9f, 0.4f, 0.1f, 0.7f});
    e = call<QString>(view, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "TF edit and camera apply (" + e + ")");
    // A selection shown with "Show selection only" (the selection is ManiVault's, the toggle the view's).
    std::vector<std::uint32_t> sel;
    std::vector<std::uint8_t> mask(std::size_t(kSize) * kSize * kSize, 1);
    for (std::uint32_t v = 0; v < mask.size(); ++v)
        if (v % kSize < 12) {
            sel.push_back(v);
            mask[v] = 0;
        }
    d.volume->setSelectionIndices(sel);
    mv::events().notifyDatasetDataSelectionChanged(d.volume);
    auto* showOnly = findAction<gui::ToggleAction>(view, "Show selection only");
    check(showOnly != nullptr, "the view's \"Show selection only\"");
    if (!showOnly) finish();
    showOnly->setChecked(true);
    const int masked = int(mask.size() - sel.size());
    check(waitFor([&] { return call<int>(view, "maskedVoxels") == masked; }, 10000), "the selection is shown");
    compareWithHeadless(view, referenceSceneWith(d, view, d.phantom.embedding.raw(), mask), "project-saved");
    const QImage saved = call<QImage>(view, "grabView");
    QDir().mkpath(QFileInfo(projectFile()).absolutePath());
    QFile::remove(projectFile());
    check(saved.save(projectSide(".png")), "the view's image is kept for phase 2");
    const QStringList ids = call<QStringList>(view, "datasetIds");
    QJsonObject meta{{"scene", call<QString>(view, "sceneJson")},
                     {"volume", ids.value(0)},
                     {"embedding", ids.value(1)},
                     {"masked", masked}};
    QFile mf(projectSide(".json"));
    check(mf.open(QIODevice::WriteOnly) && mf.write(QJsonDocument(meta).toJson()) > 0, "the view's state is kept");
    mf.close();
    mv::projects().saveProject(projectFile()); // what File → Save does once a path is chosen
    check(QFileInfo(projectFile()).size() > 0, "the project is saved to " + projectFile());
}

void caseProjectOpen() {
    check(mv::projects().hasProject() && !mv::projects().getCurrentProject()->getFilePath().isEmpty(),
          "Studio opened the project given with -p");
    QFile mf(projectSide(".json"));
    check(mf.open(QIODevice::ReadOnly), "phase 1's state is there (" + mf.fileName() + ")");
    const QJsonObject meta = QJsonDocument::fromJson(mf.readAll()).object();
    const QImage saved(projectSide(".png"));
    QObject* view = nullptr;
    waitFor(
        [&] {
            for (plugin::Plugin* p : mv::plugins().getPluginsByFactory(mv::plugins().getPluginFactory("mvr Volume View")))
                view = p;
            return view != nullptr;
        },
        20000);
    check(view != nullptr, "the project restored an mvr Volume View");
    if (!view) finish();
    QMetaObject::invokeMethod(view, "setViewSize", Qt::DirectConnection, Q_ARG(int, kW), Q_ARG(int, kH));
    const bool shown = waitShown(view);
    check(shown, "the restored view shows its datasets (" + call<QString>(view, "dataError") + ")");
    const QStringList ids = call<QStringList>(view, "datasetIds");
    check(ids.value(0) == meta["volume"].toString() && ids.value(1) == meta["embedding"].toString(),
          "the same volume and embedding datasets (" + ids.join(", ") + ")");
    check(waitFor([&] { return call<int>(view, "maskedVoxels") == meta["masked"].toInt(); }, 10000),
          QString("the same selection shown (%1 voxels masked)").arg(call<int>(view, "maskedVoxels")));
    const nlohmann::json savedScene = nlohmann::json::parse(meta["scene"].toString().toStdString());
    const nlohmann::json restored = nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString());
    check(savedScene == restored, "the same TF, settings and camera (scene JSON equal)");
    if (savedScene != restored) say(QString::fromStdString("restored: " + restored.dump()));
    const QImage img = call<QImage>(view, "grabView");
    img.save(outDir() + "/project-restored.png");
    const uitest::Diff diff = uitest::compare(img, saved, 0);
    check(!saved.isNull() && img.size() == saved.size() && diff.over == 0,
          QString("the restored image equals phase 1's exactly (%1 of %2 pixels differ, max %3)")
              .arg(diff.over)
              .arg(diff.pixels)
              .arg(diff.maxDiff));
}

// ---- linked selection ----

void caseSelection() {
    Data d = makeData();
    QObject* view = openPhantomView(d);
    const Scene ref0 = referenceScene(d, view);
    const std::int64_t n = ref0.volume->voxelCount();
    int region = -1;
    std::vector<std::uint32_t> expected;
    for (int r = 0; r < ref0.tf.regionCount() && region < 0; ++r) {
        expected = voxelsOfRegion(ref0, r);
        if (!expected.empty() && std::int64_t(expected.size()) < n) region = r;
    }
    check(region >= 0, QString("a region classifies some but not all voxels (region %1, %2 voxels)").arg(region + 1).arg(expected.size()));
    // Through the view's actions: pick the region, trigger "Select voxels of region".
    auto* regionAction = findAction<gui::IntegralAction>(view, "Region");
    auto* selectAction = findAction<gui::TriggerAction>(view, "Select voxels of region");
    auto* showOnly = findAction<gui::ToggleAction>(view, "Show selection only");
    check(regionAction && selectAction && showOnly, "the view's selection actions");
    if (!regionAction || !selectAction || !showOnly) finish();
    regionAction->setValue(region + 1);
    selectAction->trigger();
    const bool got = waitFor([&] { return !d.embedding->getSelection<Points>()->indices.empty(); }, 10000);
    const std::vector<std::uint32_t> sel = sorted(d.embedding->getSelection<Points>()->indices);
    check(got && sel == expected, QString("the region's voxels are the embedding dataset's selection (%1 selected, %2 expected)")
                                      .arg(sel.size())
                                      .arg(expected.size()));
    std::vector<std::uint32_t> local;
    d.embedding->getLocalSelectionIndices(local);
    check(sorted(local) == expected, "… and its local selection (the embedding's own point indices)");
    check(sorted(d.volume->getSelection<Points>()->indices) == expected, "… and the volume dataset's selection");

    // A selection made elsewhere (on the embedding), shown with "Show selection only".
    const QImage before = call<QImage>(view, "grabView");
    auto selectElsewhere = [&](const std::function<bool(int, int, int)>& in, const QString& name) {
        std::vector<std::uint32_t> idx;
        std::vector<std::uint8_t> mask(std::size_t(n), 1);
        for (int z = 0; z < kSize; ++z)
            for (int y = 0; y < kSize; ++y)
                for (int x = 0; x < kSize; ++x)
                    if (in(x, y, z)) {
                        const auto v = std::uint32_t(x + kSize * (y + kSize * z));
                        idx.push_back(v);
                        mask[v] = 0;
                    }
        d.embedding->setSelectionIndices(idx);
        mv::events().notifyDatasetDataSelectionChanged(d.embedding->getSourceDataset<Points>());
        const int want = int(n) - int(idx.size());
        const bool masked = waitFor([&] { return call<int>(view, "maskedVoxels") == want; }, 10000);
        check(masked, name + QString(": the view masks the %1 unselected voxels (%2)").arg(want).arg(call<int>(view, "maskedVoxels")));
        Scene ref = referenceSceneWith(d, view, d.phantom.embedding.raw(), mask);
        maybeBreak(ref);
        compareWithHeadless(view, ref, name);
    };
    showOnly->setChecked(true);
    selectElsewhere([](int x, int, int) { return x < 9; }, "selection-x-lt-9");
    const QImage half = call<QImage>(view, "grabView");
    check(uitest::compare(before, half, 2).over > 50, "the selection changed the image");
    selectElsewhere([](int, int y, int z) { return y >= 5 && z < 11; }, "selection-y-z");
    check(uitest::compare(half, call<QImage>(view, "grabView"), 2).over > 50, "a new selection updates the image");
    // Off again: everything shown.
    showOnly->setChecked(false);
    check(waitFor([&] { return call<int>(view, "maskedVoxels") == 0; }, 10000), "\"Show selection only\" off: nothing masked");
    compareWithHeadless(view, referenceScene(d, view), "selection-off");
}

// ---- an embedding of a subset, and new coordinates (a re-run) ----

void caseSubset() {
    Data d = makeData();
    const std::int64_t n = std::int64_t(kSize) * kSize * kSize;
    std::vector<std::uint32_t> sub;
    std::vector<std::uint8_t> mask(std::size_t(n), 1);
    for (int z = 0; z < kSize; ++z)
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const double dx = x - 7.5, dy = y - 7.5, dz = z - 7.5;
                if (dx * dx + dy * dy + dz * dz < 6.5 * 6.5) {
                    const auto v = std::uint32_t(x + kSize * (y + kSize * z));
                    sub.push_back(v);
                    mask[v] = 0;
                }
            }
    d.volume->setSelectionIndices(sub);
    Dataset<Points> subset = d.volume->createSubsetFromSelection("object", d.volume);
    d.volume->setSelectionIndices({});
    mv::events().notifyDatasetDataSelectionChanged(d.volume);
    std::vector<unsigned int> global;
    subset->getGlobalIndices(global);
    check(subset->getNumPoints() == sub.size() && std::vector<std::uint32_t>(global.begin(), global.end()) == sub,
          QString("a subset of %1 of the %2 voxels").arg(sub.size()).arg(n));
    auto subsetXy = [&](bool swap) {
        std::vector<float> xy;
        const std::vector<float>& raw = d.phantom.embedding.raw();
        for (std::uint32_t v : sub) {
            xy.push_back(raw[2 * v + (swap ? 1 : 0)]);
            xy.push_back(raw[2 * v + (swap ? 0 : 1)]);
        }
        return xy;
    };
    // The reference: outside voxels masked, placed on the first embedded point (the bridge's
    // documented convention: the embedding's bounds are those of the real points).
    auto fullXy = [&](const std::vector<float>& xy) {
        std::vector<float> full(std::size_t(2 * n));
        for (std::int64_t v = 0; v < n; ++v) {
            full[std::size_t(2 * v)] = xy[0];
            full[std::size_t(2 * v + 1)] = xy[1];
        }
        for (std::size_t i = 0; i < sub.size(); ++i) {
            full[2 * std::size_t(sub[i])] = xy[2 * i];
            full[2 * std::size_t(sub[i]) + 1] = xy[2 * i + 1];
        }
        return full;
    };
    Dataset<Points> emb = makeEmbedding("object embedding", subset, subsetXy(false));
    QObject* view = openView({d.volume, emb});
    if (!view) finish();
    const bool shown = waitShown(view);
    check(shown, "the view shows volume + the subset's embedding (" + call<QString>(view, "dataError") + ")");
    const QString err = call<QString>(view, "applySceneJson",
                                      Q_ARG(QString, QString::fromStdString(sceneToJson(makePhantomScene(d.phantom)).dump())));
    check(err.isEmpty(), "the phantom's TF and camera apply (" + err + ")");
    check(call<int>(view, "maskedVoxels") == int(n - std::int64_t(sub.size())),
          QString("voxels outside the subset are background (%1 masked)").arg(call<int>(view, "maskedVoxels")));
    Scene ref = referenceSceneWith(d, view, fullXy(subsetXy(false)), mask);
    maybeBreak(ref);
    compareWithHeadless(view, ref, "subset");
    const QImage first = call<QImage>(view, "grabView");
    // New coordinates written into the embedding (what a re-run t-SNE does): re-classified in place.
    const int rev = call<int>(view, "dataRevision");
    emb->setData(subsetXy(true), 2);
    mv::events().notifyDatasetDataChanged(emb);
    check(waitFor([&] { return call<int>(view, "dataRevision") > rev; }, 10000), "dataChanged rebuilt the view's data");
    Scene ref2 = referenceSceneWith(d, view, fullXy(subsetXy(true)), mask);
    maybeBreak(ref2);
    compareWithHeadless(view, ref2, "subset-new-coordinates");
    check(uitest::compare(first, call<QImage>(view, "grabView"), 2).over > 50, "the new coordinates changed the image");
}

// ---- end to end with ManiVault's own t-SNE analysis (issue 25) ----

void caseTsne() {
    if (!mv::plugins().getPluginFactory("tSNE Analysis")) {
        say("SKIP the tSNE Analysis plugin is not installed in Studio's Plugins folder");
        return;
    }
    Data d = makeData();
    auto* tsne = dynamic_cast<plugin::AnalysisPlugin*>(mv::plugins().requestPlugin("tSNE Analysis", {d.volume}));
    check(tsne != nullptr, "ManiVault's tSNE Analysis starts on the volume");
    if (!tsne) finish();
    // Its settings are children of the plugin, moved under its output dataset (addAction): look in both.
    Dataset<Points> out = tsne->getOutputDataset<Points>();
    auto find = [&](auto* tag, const QString& text) {
        using A = std::remove_pointer_t<decltype(tag)>;
        for (QObject* root : {static_cast<QObject*>(tsne), static_cast<QObject*>(out.get())})
            if (root)
                for (A* a : root->findChildren<A*>())
                    if (a->text() == text) return a;
        check(false, "the t-SNE plugin has an action \"" + text + "\"");
        return static_cast<A*>(nullptr);
    };
    auto* gd = find(static_cast<gui::OptionAction*>(nullptr), "GD implementation");
    auto* newSeed = find(static_cast<gui::ToggleAction*>(nullptr), "New seed on re-initialization");
    auto* seed = find(static_cast<gui::IntegralAction*>(nullptr), "Random seed");
    auto* iterations = find(static_cast<gui::IntegralAction*>(nullptr), "New iterations");
    auto* computed = find(static_cast<gui::IntegralAction*>(nullptr), "Computed iterations");
    auto* running = find(static_cast<gui::ToggleAction*>(nullptr), "Running");
    auto* start = find(static_cast<gui::TriggerAction*>(nullptr), "Start");
    if (!gd || !newSeed || !seed || !iterations || !computed || !running || !start) finish();
    gd->setCurrentText("CPU"); // Barnes-Hut: the GPU (A-tSNE) descent stalls on llvmpipe
    newSeed->setChecked(false);
    seed->setValue(42);
    iterations->setValue(200);
    check(gd->getCurrentText() == "CPU" && seed->getValue() == 42, "CPU gradient descent, seed 42, 200 iterations");
    start->trigger();
    // Its task: "Computed iterations" reaches the last one, "Running" goes off.
    const bool done = waitFor([&] { return computed->getValue() >= 199 && !running->isChecked(); }, 90000);
    check(done, QString("the t-SNE finished (%1 iterations)").arg(computed->getValue()));
    check(out.isValid() && out->getNumDimensions() == 2 && out->isDerivedData(),
          "its output is a 2-D dataset derived from the volume");
    QObject* view = openView({d.volume, out});
    if (!view) finish();
    const bool shown = waitShown(view);
    check(shown, "the mvr view shows volume + the t-SNE output (" + call<QString>(view, "dataError") + ")");
    // The embedding as ManiVault holds it (exported), for the headless side.
    std::vector<float> xy(std::size_t(out->getNumPoints()) * 2);
    std::vector<int> dims{0, 1};
    out->populateDataForDimensions<std::vector<float>, std::vector<int>>(xy, dims);
    // A region drawn through the plugin: a rectangle around the centre voxel's t-SNE position.
    const glm::dvec2 c = Embedding(xy, "t-SNE").normalized(std::int64_t(kSize / 2) * (1 + kSize + kSize * kSize));
    Scene s = makePhantomScene(d.phantom);
    s.tf = TransferFunction{};
    TfRegion r;
    r.rectMin = glm::max(c - 0.15, glm::dvec2(0.0));
    r.rectMax = glm::min(c + 0.15, glm::dvec2(1.0));
    r.color = {0.9f, 0.5f, 0.1f, 0.8f};
    s.tf.addRegion(r);
    const QString e = call<QString>(view, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "a region drawn through the plugin (" + e + ")");
    Scene ref = referenceSceneWith(d, view, xy, {});
    const std::vector<std::uint32_t> expected = voxelsOfRegion(ref, 0);
    check(!expected.empty() && expected.size() < std::size_t(ref.volume->voxelCount()),
          QString("the region classifies %1 voxels (headless, t-SNE embedding)").arg(expected.size()));
    auto* regionAction = findAction<gui::IntegralAction>(view, "Region");
    auto* selectAction = findAction<gui::TriggerAction>(view, "Select voxels of region");
    check(regionAction && selectAction, "the view's selection actions");
    if (!regionAction || !selectAction) finish();
    regionAction->setValue(1);
    selectAction->trigger();
    waitFor([&] { return !out->getSelection<Points>()->indices.empty(); }, 10000);
    check(sorted(out->getSelection<Points>()->indices) == expected,
          QString("the region's voxels are the t-SNE dataset's selection (%1)").arg(out->getSelection<Points>()->indices.size()));
    maybeBreak(ref);
    compareWithHeadless(view, ref, "tsne");
}

// ---- the README's screenshot: Studio's whole main window ----

void caseScreenshot() {
    QMainWindow* w = Application::getMainWindow();
    w->showNormal();
    w->resize(1400, 860);
    Data d = makeData();
    plugin::ViewPlugin* v = mv::plugins().requestViewPlugin("mvr Volume View", nullptr, gui::DockAreaFlag::Right, {d.volume, d.embedding});
    check(v != nullptr, "the view opens");
    if (!v) finish();
    v->loadData({d.volume, d.embedding});
    check(waitShown(v), "the view shows the phantom");
    Scene s = makePhantomScene(d.phantom);
    s.settings.background = {0.12f, 0.12f, 0.14f, 1.f};
    QString e = call<QString>(v, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "the phantom's scene applies (" + e + ")");
    e = call<QString>(v, "setSetting", Q_ARG(QString, "mode"), Q_ARG(QString, QString("embedded")));
    check(e.isEmpty(), "mode embedded (" + e + ")");
    // Readable panels: ADS gives the docked panels their minimum widths; widen the outer columns of
    // the view's dock layout (left: Data, Selection, settings; right: TF editor, material matrix).
    waitFor([&] { return v->getWidget().width() > 0 && w->isVisible(); }, 5000);
    for (QSplitter* sp : w->findChildren<QSplitter*>()) {
        if (sp->orientation() == Qt::Horizontal && sp->count() == 3) {
            const int total = sp->width();
            sp->setSizes({330, std::max(200, total - 330 - 420), 420});
        } else if (sp->orientation() == Qt::Vertical && sp->count() == 3) { // Data, Selection, settings
            sp->setSizes({250, 170, std::max(100, sp->height() - 420)});
        } else if (sp->orientation() == Qt::Vertical && sp->count() == 2) { // TF editor, material matrix
            sp->setSizes({sp->height() * 3 / 5, sp->height() * 2 / 5});
        }
    }
    // Show the settings panel's first tab (Rendering): ADS makes the last docked tab current.
    std::map<QWidget*, std::vector<QWidget*>> tabs;
    for (QWidget* t : w->findChildren<QWidget*>())
        if (QString(t->metaObject()->className()) == "ads::CDockWidgetTab" && t->isVisible()) tabs[t->parentWidget()].push_back(t);
    for (auto& [parent, list] : tabs) {
        if (list.size() < 4) continue;
        QWidget* first = *std::min_element(list.begin(), list.end(), [](QWidget* a, QWidget* b) { return a->x() < b->x(); });
        const QPointF c(first->width() / 2.0, first->height() / 2.0);
        QMouseEvent press(QEvent::MouseButtonPress, c, first->mapToGlobal(c), Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
        QMouseEvent release(QEvent::MouseButtonRelease, c, first->mapToGlobal(c), Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
        QCoreApplication::sendEvent(first, &press);
        QCoreApplication::sendEvent(first, &release);
    }
    // Settle: until the window has its size and the view has rendered at its final size.
    QSize last;
    int lastAttempts = -1, stable = 0;
    const bool settled = waitFor(
        [&] {
            const QSize now = v->getWidget().size();
            const int attempts = call<int>(v, "renderAttempts");
            stable = (now == last && attempts == lastAttempts && call<bool>(v, "hasFrame")) ? stable + 1 : 0;
            last = now;
            lastAttempts = attempts;
            return stable >= 25; // 25 polls (≥ 0.5 s) without a resize or a new frame
        },
        20000);
    check(settled, "the window and the view settled");
    const QImage shot = w->grab().toImage();
    const QString file = qEnvironmentVariable("MVR_MV_SCREENSHOT", outDir() + "/manivault.png");
    check(shot.save(file), QString("the main window (%1x%2) grabbed into %3").arg(shot.width()).arg(shot.height()).arg(file));
    check(distinctColours(shot) > 50, "not a blank picture");
}

// ---- the loader plugin "mvr volume" (issue 19 item 5) ----

struct LoaderRun {
    QObject* loader = nullptr;
    QString dialog; // the error dialog's title and text, if one was shown
};

// Loads through the loader as File → Import does (requestPlugin calls its loadData), the files
// passed by MVR_MV_LOADER_* instead of file dialogs. An error dialog is read and closed.
LoaderRun runLoader(const QString& file, const QString& embedding = {}, const QString& mask = {}) {
    auto setEnv = [](const char* name, const QString& v) {
        if (v.isEmpty()) qunsetenv(name);
        else qputenv(name, v.toUtf8());
    };
    setEnv("MVR_MV_LOADER_FILE", file);
    setEnv("MVR_MV_LOADER_EMBEDDING", embedding);
    setEnv("MVR_MV_LOADER_MASK", mask);
    LoaderRun r;
    QTimer closer;
    QObject::connect(&closer, &QTimer::timeout, [&] {
        if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
            r.dialog += box->windowTitle() + ": " + box->text();
            box->done(QMessageBox::Ok);
        }
    });
    closer.start(50);
    r.loader = mv::plugins().requestPlugin("mvr volume");
    closer.stop();
    for (const char* n : {"MVR_MV_LOADER_FILE", "MVR_MV_LOADER_EMBEDDING", "MVR_MV_LOADER_MASK"}) qunsetenv(n);
    return r;
}

QString phantomDir() { return qEnvironmentVariable("MVR_MV_PHANTOM_DIR"); }
QString fmriDir() { return qEnvironmentVariable("MVR_MV_FMRI_DIR"); }
std::filesystem::path fsPath(const QString& s) { return std::filesystem::path(s.toStdString()); }
int datasetCount() { return int(mv::data().getAllDatasets().size()); }
int viewCount() { return int(mv::plugins().getPluginsByType(plugin::Type::VIEW).size()); }

Dataset<Points> datasetById(const QString& id) { return mv::data().getDataset<Points>(id); }

std::vector<float> allValues(const Dataset<Points>& d) {
    std::vector<float> v(std::size_t(d->getNumPoints()) * d->getNumDimensions());
    std::vector<int> dims(d->getNumDimensions());
    std::iota(dims.begin(), dims.end(), 0);
    d->populateDataForDimensions<std::vector<float>, std::vector<int>>(v, dims);
    return v;
}

// A loaded volume dataset against mvr's own reader of the same file: sizes, properties, values.
void checkVolumeDataset(const Dataset<Points>& d, const Volume& ref, const QString& what) {
    check(d.isValid(), what + ": the volume dataset exists");
    if (!d.isValid()) return;
    check(d->getNumPoints() == std::uint64_t(ref.voxelCount()) && int(d->getNumDimensions()) == ref.dims(),
          QString("%1: %2 points x %3 dims (mvr reads %4 x %5)")
              .arg(what).arg(d->getNumPoints()).arg(d->getNumDimensions()).arg(ref.voxelCount()).arg(ref.dims()));
    check(d->getProperty("xDim").toInt() == ref.width() && d->getProperty("yDim").toInt() == ref.height() &&
              d->getProperty("zDim").toInt() == ref.depth(),
          QString("%1: xDim/yDim/zDim %2 x %3 x %4")
              .arg(what).arg(d->getProperty("xDim").toInt()).arg(d->getProperty("yDim").toInt()).arg(d->getProperty("zDim").toInt()));
    const QVariantList sp = d->getProperty("spacing").toList();
    check(sp.size() == 3 && sp[0].toDouble() == ref.spacing().x && sp[1].toDouble() == ref.spacing().y &&
              sp[2].toDouble() == ref.spacing().z,
          QString("%1: spacing %2, %3, %4").arg(what).arg(ref.spacing().x).arg(ref.spacing().y).arg(ref.spacing().z));
    bool namesOk = int(d->getDimensionNames().size()) == ref.dims();
    for (int k = 0; namesOk && k < ref.dims(); ++k)
        namesOk = d->getDimensionNames()[std::size_t(k)].toStdString() == ref.dimensionName(k);
    check(namesOk, what + ": dimension names as mvr reads them (" + (ref.dims() ? QString::fromStdString(ref.dimensionName(0)) : QString()) + ", ...)");
    std::vector<float> vals = allValues(d);
    if (qEnvironmentVariable("MVR_MV_BREAK") == "1" && !vals.empty()) vals[0] += 1.f;
    check(vals == ref.values(), what + ": every value equals mvr's reader's (exact)");
}

void checkEmbeddingDataset(const Dataset<Points>& e, const Dataset<Points>& of, const std::vector<float>& expected,
                           const QString& what) {
    check(e.isValid() && e->isDerivedData() && e->getParent().isValid() && e->getParent()->getId() == of->getId() &&
              e->getSourceDataset<Points>()->getId() == of->getId(),
          what + ": the embedding is derived from " + (of.isValid() ? of->getGuiName() : QString("?")));
    if (!e.isValid()) return;
    check(e->getNumDimensions() == 2 && e->getNumPoints() * 2 == expected.size(),
          QString("%1: embedding %2 x %3").arg(what).arg(e->getNumPoints()).arg(e->getNumDimensions()));
    check(allValues(e) == expected, what + ": embedding values equal mvr's reader's (exact)");
}

void caseLoaderVolume() {
    // The phantom (`mvr phantom`, NRRD) with its embedding and mask: volume, subset, embedding.
    const QString p = phantomDir();
    const Volume ref = io::readVolume(fsPath(p + "/volume.nrrd"));
    const Embedding refEmb = io::readEmbedding(fsPath(p + "/embedding.npy"), ref.voxelCount());
    const std::vector<std::uint8_t> mask = io::readMask(fsPath(p + "/mask.npy"), ref.size());
    std::vector<std::uint32_t> kept;
    std::vector<float> keptXy;
    for (std::int64_t v = 0; v < ref.voxelCount(); ++v)
        if (!mask[std::size_t(v)]) {
            kept.push_back(std::uint32_t(v));
            keptXy.push_back(refEmb.raw()[2 * std::size_t(v)]);
            keptXy.push_back(refEmb.raw()[2 * std::size_t(v) + 1]);
        }
    int before = datasetCount();
    LoaderRun r = runLoader(p + "/volume.nrrd", p + "/embedding.npy", p + "/mask.npy");
    check(r.loader && r.dialog.isEmpty(), "the phantom (NRRD + .npy embedding + mask) loads without an error (" + r.dialog + ")");
    if (!r.loader) finish();
    QStringList ids = call<QStringList>(r.loader, "createdDatasetIds");
    check(ids.size() == 3 && datasetCount() == before + 3, QString("volume, unmasked subset, embedding created (%1)").arg(ids.size()));
    if (ids.size() != 3) finish();
    Dataset<Points> vol = datasetById(ids[0]), sub = datasetById(ids[1]), emb = datasetById(ids[2]);
    checkVolumeDataset(vol, ref, "phantom");
    std::vector<unsigned int> global;
    sub->getGlobalIndices(global);
    check(!sub->isFull() && std::vector<std::uint32_t>(global.begin(), global.end()) == kept,
          QString("the subset holds the %1 unmasked voxels of %2").arg(kept.size()).arg(ref.voxelCount()));
    checkEmbeddingDataset(emb, sub, keptXy, "phantom");
    // The view accepts what the loader made (the embedding of the subset: the rest is background).
    QObject* view = openView({vol, emb});
    check(view && waitShown(view), "the mvr view shows the loaded phantom");
    if (view)
        check(call<int>(view, "maskedVoxels") == int(ref.voxelCount()) - int(kept.size()),
              QString("the masked voxels are background in the view (%1)").arg(call<int>(view, "maskedVoxels")));

    // Real data: NIfTI + .npy, no mask: the embedding is derived from the volume itself.
    const Volume fref = io::readVolume(fsPath(fmriDir() + "/volume.nii"));
    const Embedding femb = io::readEmbedding(fsPath(fmriDir() + "/embedding.npy"), fref.voxelCount());
    before = datasetCount();
    r = runLoader(fmriDir() + "/volume.nii", fmriDir() + "/embedding.npy");
    ids = r.loader ? call<QStringList>(r.loader, "createdDatasetIds") : QStringList{};
    check(r.dialog.isEmpty() && ids.size() == 2 && datasetCount() == before + 2,
          "fmri1 (NIfTI + .npy) loads as volume + embedding (" + r.dialog + ")");
    if (ids.size() == 2) {
        checkVolumeDataset(datasetById(ids[0]), fref, "fmri1");
        checkEmbeddingDataset(datasetById(ids[1]), datasetById(ids[0]), femb.raw(), "fmri1");
    }

    // Raw + JSON sidecar (written here by mvr's writer from the phantom), no embedding.
    const QString raw = outDir() + "/phantom.raw";
    io::writeVolume(ref, fsPath(raw), io::VolumeFormat::Raw);
    const Volume rref = io::readVolume(fsPath(raw));
    before = datasetCount();
    r = runLoader(raw);
    ids = r.loader ? call<QStringList>(r.loader, "createdDatasetIds") : QStringList{};
    check(r.dialog.isEmpty() && ids.size() == 1 && datasetCount() == before + 1,
          "a raw file + JSON sidecar loads as one volume dataset (" + r.dialog + ")");
    if (ids.size() == 1) checkVolumeDataset(datasetById(ids[0]), rref, "raw");
}

// Opens `scene` through the loader; returns the view it opened (null: failed, checks logged).
QObject* openSceneThroughLoader(const QString& scene, int expectDatasets) {
    const int before = datasetCount();
    LoaderRun r = runLoader(scene);
    check(r.loader && r.dialog.isEmpty(), "the scene " + scene + " opens without an error (" + r.dialog + ")");
    if (!r.loader) return nullptr;
    check(datasetCount() == before + expectDatasets, QString("%1 datasets created").arg(datasetCount() - before));
    QObject* view = call<QObject*>(r.loader, "sceneView");
    check(view != nullptr, "an mvr Volume View opened on them");
    if (!view) return nullptr;
    QMetaObject::invokeMethod(view, "setViewSize", Qt::DirectConnection, Q_ARG(int, kW), Q_ARG(int, kH));
    check(waitFor([&] { return call<bool>(r.loader, "sceneApplied"); }, 30000), "the scene's TF, settings and camera applied");
    check(waitShown(view), "the view shows the scene (" + call<QString>(view, "dataError") + ")");
    return view;
}

void caseLoaderScene() {
    // fmri1: the committed scene (NIfTI volume, .npy embedding, 4 regions, embedded mode).
    QObject* view = openSceneThroughLoader(fmriDir() + "/scene.json", 2);
    if (!view) finish();
    Scene ref = loadScene(fsPath(fmriDir() + "/scene.json"));
    const Scene shown = sceneFromJson(nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString()), "<view>");
    check(shown.tf.regionCount() == ref.tf.regionCount() && shown.settings.mode == ref.settings.mode,
          QString("the view has the scene's %1 regions and mode %2").arg(shown.tf.regionCount()).arg(QString::fromStdString(std::string(renderModeName(shown.settings.mode)))));
    // fmri1's scene has no camera: the view frames the volume itself (for its own aspect), so the
    // reference renders with the view's camera; everything else is the file's.
    check(!ref.camera && shown.camera, "fmri1 has no camera; the view framed the volume");
    ref.camera = shown.camera;
    maybeBreak(ref);
    compareWithHeadless(view, ref, "loader-fmri1-scene");
    // The phantom's scene (NRRD, mask, embedding, a camera): the mask becomes the unmasked subset.
    view = openSceneThroughLoader(phantomDir() + "/scene.json", 3);
    if (!view) finish();
    Scene pref = loadScene(fsPath(phantomDir() + "/scene.json"));
    const Scene pshown = sceneFromJson(nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString()), "<view>");
    check(pref.camera && pshown.camera && *pshown.camera == *pref.camera, "the view has the phantom scene's camera");
    check(pshown.tf.regionCount() == pref.tf.regionCount() && pshown.settings.mode == pref.settings.mode,
          QString("the view has the phantom scene's %1 regions").arg(pshown.tf.regionCount()));
    maybeBreak(pref);
    compareWithHeadless(view, pref, "loader-phantom-scene");
    check(call<int>(view, "maskedVoxels") == int(pref.volume->maskedCount()),
          QString("the scene's masked voxels are background (%1 of %2)").arg(call<int>(view, "maskedVoxels")).arg(pref.volume->maskedCount()));
}

void caseLoaderBad() {
    const QString p = phantomDir(), out = outDir();
    // A truncated NRRD: the phantom's, cut short.
    QFile src(p + "/volume.nrrd");
    src.open(QIODevice::ReadOnly);
    const QByteArray bytes = src.readAll();
    QFile trunc(out + "/truncated.nrrd");
    trunc.open(QIODevice::WriteOnly);
    trunc.write(bytes.left(bytes.size() - 1000));
    trunc.close();
    // A scene whose embedding has another N (fmri1's 1800 points for the phantom's 12³ voxels).
    QDir().mkpath(out + "/wrong-n");
    QFile fmriScene(fmriDir() + "/scene.json");
    fmriScene.open(QIODevice::ReadOnly);
    nlohmann::json sj = nlohmann::json::parse(fmriScene.readAll().toStdString());
    sj["volume"]["file"] = (p + "/volume.nrrd").toStdString();
    sj["embedding"]["file"] = (fmriDir() + "/embedding.npy").toStdString();
    {
        QFile f(out + "/wrong-n/scene.json");
        f.open(QIODevice::WriteOnly);
        f.write(QByteArray::fromStdString(sj.dump(1)));
    }
    // A raw volume with a NaN value (written by hand: mvr's writer refuses NaN).
    {
        const float v[8] = {0, 1, 2, std::nanf(""), 4, 5, 6, 7};
        QFile f(out + "/nan.raw");
        f.open(QIODevice::WriteOnly);
        f.write(reinterpret_cast<const char*>(v), sizeof v);
        QFile s(out + "/nan.raw.json");
        s.open(QIODevice::WriteOnly);
        s.write(R"({"size":[2,2,2],"dims":1,"dtype":"float32","endian":"little"})");
    }
    // What mvr's own readers say about each (the dialog must carry that text).
    auto mvrError = [](const std::function<void()>& f) {
        try {
            f();
        } catch (const std::exception& e) {
            return QString::fromUtf8(e.what());
        }
        return QString();
    };
    struct Bad {
        QString name, file, embedding;
        QString expect;
    };
    const std::vector<Bad> cases = {
        {"a missing file", out + "/no-such-volume.nrrd", {},
         mvrError([&] { io::readVolume(fsPath(out + "/no-such-volume.nrrd")); })},
        {"a truncated NRRD", out + "/truncated.nrrd", {}, mvrError([&] { io::readVolume(fsPath(out + "/truncated.nrrd")); })},
        {"NaN values", out + "/nan.raw", {}, mvrError([&] { io::readVolume(fsPath(out + "/nan.raw")); })},
        {"an embedding with another N", p + "/volume.nrrd", fmriDir() + "/embedding.npy",
         mvrError([&] { io::readEmbedding(fsPath(fmriDir() + "/embedding.npy"), 12 * 12 * 12); })},
        {"a scene whose embedding has another N", out + "/wrong-n/scene.json", {},
         mvrError([&] { loadScene(fsPath(out + "/wrong-n/scene.json")); })},
    };
    for (const Bad& b : cases) {
        const int datasets = datasetCount(), views = viewCount();
        const LoaderRun r = runLoader(b.file, b.embedding);
        check(!b.expect.isEmpty(), b.name + ": mvr's reader refuses it (" + b.expect + ")");
        check(!b.expect.isEmpty() && r.dialog.contains(b.expect), b.name + ": the error dialog says \"" + r.dialog + "\"");
        check(r.loader && call<QString>(r.loader, "lastError") == b.expect, b.name + ": the loader's lastError is mvr's message");
        int expectedDatasets = datasets;
        if (qEnvironmentVariable("MVR_MV_BREAK") == "1") ++expectedDatasets;
        check(datasetCount() == expectedDatasets && viewCount() == views,
              QString("%1: nothing created (%2 datasets, %3 views before; %4, %5 after)")
                  .arg(b.name).arg(datasets).arg(views).arg(datasetCount()).arg(viewCount()));
    }
    // Studio still runs and loads a good file.
    const int before = datasetCount();
    const LoaderRun r = runLoader(p + "/volume.nrrd", p + "/embedding.npy");
    check(r.dialog.isEmpty() && datasetCount() == before + 2, "after the bad files a good one still loads");
}

// The full-data modes' progress in ManiVault's own UI: the view's task runs while a progressive run
// goes, reports fractions inside (0, 1), is finished at the end with the headless image; killing it
// (what the task's Abort button does) stops a run: the view stops taking steps, the task is aborted.
void caseProgress() {
    Data d = makeData();
    QObject* view = openPhantomView(d);
    auto* task = qobject_cast<Task*>(call<QObject*>(view, "progressTask"));
    check(task != nullptr, "the view has a progress task");
    if (!task) finish();
    int running = 0, inside = 0;
    QObject::connect(task, &Task::statusChangedToRunning, task, [&] { ++running; });
    QObject::connect(task, &Task::progressChanged, task, [&](float p) { inside += p > 0.f && p < 1.f; });
    // Exact search (identical neighbours for the view and the headless reference) and a small
    // memory budget (a run of many steps).
    for (auto [k, v] : {std::pair{"full_data.backend", "exact"}, std::pair{"full_data.memory_budget_mb", "1"},
                        std::pair{"mode", "full"}}) {
        const QString e = call<QString>(view, "setSetting", Q_ARG(QString, QString(k)), Q_ARG(QString, QString(v)));
        check(e.isEmpty(), QString("%1=%2 through its action (%3)").arg(k, v, e));
    }
    const bool done = waitFor([&] { return running > 0 && !call<bool>(view, "running") && task->isFinished(); }, 90000);
    check(done, QString("the task ran and finished (status %1)").arg(int(task->getStatus())));
    check(inside >= 1, QString("the task reported progress inside (0, 1): %1 times").arg(inside));
    Scene ref = referenceScene(d, view);
    maybeBreak(ref);
    compareWithHeadless(view, ref, "full-finished");
    // A new run (another step size), killed as soon as it runs: the kill is queued from the task's
    // own "running" signal, so it lands before the run's next step however fast the machine is.
    const int runsBefore = running;
    bool killed = false;
    QObject::connect(task, &Task::statusChangedToRunning, task, [&] {
        if (running > runsBefore && !killed) {
            killed = true;
            QMetaObject::invokeMethod(task, [task] { task->kill(); }, Qt::QueuedConnection);
        }
    });
    const QString e = call<QString>(view, "setSetting", Q_ARG(QString, "step_size"), Q_ARG(QString, QString("0.3")));
    check(e.isEmpty(), "step_size=0.3 (" + e + ")");
    const bool started = waitFor([&] { return killed; }, 30000);
    check(started, "a new run starts and the task runs again");
    const bool stopped = waitFor([&] { return !call<bool>(view, "running") && task->isAborted(); }, 30000);
    check(stopped, QString("killing the task stops the run and the task is aborted (status %1)").arg(int(task->getStatus())));
    const int steps = call<int>(view, "renderAttempts");
    waitFor([] { return false; }, 300); // events keep flowing: no step is taken after the abort
    check(call<int>(view, "renderAttempts") == steps && !call<bool>(view, "running"), "no step after the abort");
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
    else if (which == "project-save") caseProjectSave();
    else if (which == "project-open") caseProjectOpen();
    else if (which == "selection") caseSelection();
    else if (which == "subset") caseSubset();
    else if (which == "screenshot") caseScreenshot();
    else if (which == "tsne") caseTsne();
    else if (which == "loader-volume") caseLoaderVolume();
    else if (which == "loader-scene") caseLoaderScene();
    else if (which == "loader-bad") caseLoaderBad();
    else if (which == "progress") caseProgress();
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
