// The view cases of the `manivault` tests: modes, TF edits, bad data, projects, selection, subsets, progress and the README screenshot (tests/manivault/README.md).
// glad (through StudioTestUtil.h's render headers) before any Qt GL header.
#include "../../ui/StudioTestUtil.h"

#include "DriverSupport.h"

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
    std::vector<float> vals(d.phantom.volume.values().begin(), d.phantom.volume.values().end());
    // N ≠ W·H·Z: one slice fewer than the grid says.
    std::vector<float> fewer(vals.begin(), vals.end() - std::ptrdiff_t(kSize * kSize * kDims));
    Dataset<Points> shortVol = makeVolume("short", fewer, kDims, d.phantom.volume.size());
    Dataset<Points> shortEmb = makeEmbedding("short emb", shortVol,
                                             std::vector<float>(std::size_t(kSize * kSize * (kSize - 1) * 2), 0.5f));
    // No grid properties at all.
    Dataset<Points> noGrid = makeVolume("no grid", vals, kDims, {}, false);
    Dataset<Points> noGridEmb = makeEmbedding("no grid emb", noGrid, d.phantom.embedding.rawCopy());
    // A 3-D "embedding".
    std::vector<float> xyz(std::size_t(kSize * kSize * kSize * 3), 0.25f);
    Dataset<Points> emb3 = mv::data().createDerivedDataset<Points>("3-D", d.volume, d.volume);
    emb3->setData(std::move(xyz), 3);
    // An embedding of another dataset (same size).
    Dataset<Points> other = makeVolume("other", vals, kDims, d.phantom.volume.size());
    Dataset<Points> otherEmb = makeEmbedding("other emb", other, d.phantom.embedding.rawCopy());
    // NaN values in the volume.
    std::vector<float> nanVals = vals;
    nanVals[37] = std::nanf("");
    Dataset<Points> nanVol = makeVolume("nan", nanVals, kDims, d.phantom.volume.size());
    Dataset<Points> nanEmb = makeEmbedding("nan emb", nanVol, d.phantom.embedding.rawCopy());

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
    compareWithHeadless(view, referenceSceneWith(d, view, d.phantom.embedding.rawCopy(), mask), "project-saved");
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
        Scene ref = referenceSceneWith(d, view, d.phantom.embedding.rawCopy(), mask);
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
    const ObjectSubset o = makeObjectSubset(d);
    const std::vector<std::uint32_t>& sub = o.voxels;
    const std::vector<std::uint8_t>& mask = o.mask;
    auto subsetXy = [&](bool swap) {
        std::vector<float> xy;
        const ValueSpan raw = d.phantom.embedding.raw();
        for (std::uint32_t v : sub) {
            xy.push_back(raw[2 * v + (swap ? 1 : 0)]);
            xy.push_back(raw[2 * v + (swap ? 0 : 1)]);
        }
        return xy;
    };
    auto fullXy = [&](const std::vector<float>& xy) { return o.perVoxel(xy); };
    Dataset<Points> subset = o.subset;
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
    // Counted by signal: ManiVault may move an aborted task on (to idle) before a poll sees it.
    int aborted = 0;
    QObject::connect(task, &Task::statusChangedToAborted, task, [&] { ++aborted; });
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
    const bool stopped = waitFor([&] { return !call<bool>(view, "running") && (aborted > 0 || task->isAborted()); }, 30000);
    check(stopped, QString("killing the task stops the run and the task is aborted (status %1, %2 aborted signal(s))")
                       .arg(int(task->getStatus())).arg(aborted));
    const int steps = call<int>(view, "renderAttempts");
    waitFor([] { return false; }, 300); // events keep flowing: no step is taken after the abort
    check(call<int>(view, "renderAttempts") == steps && !call<bool>(view, "running"), "no step after the abort");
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
    arrangeDocks(w, v);
    const QImage shot = w->grab().toImage();
    const QString file = qEnvironmentVariable("MVR_MV_SCREENSHOT", outDir() + "/manivault.png");
    check(shot.save(file), QString("the main window (%1x%2) grabbed into %3").arg(shot.width()).arg(shot.height()).arg(file));
    check(distinctColours(shot) > 50, "not a blank picture");
}

} // namespace mvr::mvtest
