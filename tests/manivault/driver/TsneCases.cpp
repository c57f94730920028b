// The end-to-end cases of the `manivault` tests: ManiVault's own t-SNE analysis feeding the mvr view (tests/manivault/README.md).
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
#include <AbstractPluginManager.h>
#include <CoreInterface.h>
#include <PointData/PointData.h>
#include <actions/IntegralAction.h>
#include <actions/OptionAction.h>
#include <actions/ToggleAction.h>
#include <actions/TriggerAction.h>
#include <DataHierarchyItem.h>

#include <glm/geometric.hpp>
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

bool tsneInstalled() {
    if (mv::plugins().getPluginFactory("tSNE Analysis")) return true;
    say("SKIP the tSNE Analysis plugin is not installed in Studio's Plugins folder");
    return false;
}

// ManiVault's own tSNE Analysis on `input` with the CPU (Barnes-Hut) gradient descent, seed 42 and
// `iterations` iterations, run to the end; returns its output (invalid: failed, checks logged).
Dataset<Points> runTsne(const Dataset<Points>& input, int iterations) {
    auto* tsne = dynamic_cast<plugin::AnalysisPlugin*>(mv::plugins().requestPlugin("tSNE Analysis", {input}));
    check(tsne != nullptr, "ManiVault's tSNE Analysis starts on " + input->getGuiName());
    if (!tsne) return {};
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
    auto* iters = find(static_cast<gui::IntegralAction*>(nullptr), "New iterations");
    auto* computed = find(static_cast<gui::IntegralAction*>(nullptr), "Computed iterations");
    auto* running = find(static_cast<gui::ToggleAction*>(nullptr), "Running");
    auto* start = find(static_cast<gui::TriggerAction*>(nullptr), "Start");
    if (!gd || !newSeed || !seed || !iters || !computed || !running || !start) return {};
    gd->setCurrentText("CPU"); // Barnes-Hut: the GPU (A-tSNE) descent stalls on llvmpipe
    newSeed->setChecked(false);
    seed->setValue(42);
    iters->setValue(iterations);
    check(gd->getCurrentText() == "CPU" && seed->getValue() == 42,
          QString("CPU gradient descent, seed 42, %1 iterations").arg(iterations));
    start->trigger();
    // Its task: "Computed iterations" reaches the last one, "Running" goes off.
    const bool done = waitFor([&] { return computed->getValue() >= iterations - 1 && !running->isChecked(); }, 90000);
    check(done, QString("the t-SNE finished (%1 iterations)").arg(computed->getValue()));
    check(out.isValid() && out->getNumDimensions() == 2 && out->isDerivedData() &&
              out->getNumPoints() == input->getNumPoints(),
          QString("its output is a 2-D dataset derived from %1 (%2 points)").arg(input->getGuiName()).arg(out.isValid() ? out->getNumPoints() : 0));
    return done ? out : Dataset<Points>{};
}

// The t-SNE output as ManiVault holds it (exported), for the headless side.
std::vector<float> exportXy(const Dataset<Points>& out) {
    std::vector<float> xy(std::size_t(out->getNumPoints()) * 2);
    std::vector<int> dims{0, 1};
    out->populateDataForDimensions<std::vector<float>, std::vector<int>>(xy, dims);
    return xy;
}

// A scene with one region: a rectangle of half-width 0.15 around voxel `v`'s normalised position.
Scene regionAround(const Data& d, const std::vector<float>& fullXy, std::int64_t v) {
    const glm::dvec2 c = Embedding(fullXy, "t-SNE").normalized(v);
    Scene s = makePhantomScene(d.phantom);
    s.tf = TransferFunction{};
    TfRegion r;
    r.rectMin = glm::max(c - 0.15, glm::dvec2(0.0));
    r.rectMax = glm::min(c + 0.15, glm::dvec2(1.0));
    r.color = {0.9f, 0.5f, 0.1f, 0.8f};
    s.tf.addRegion(r);
    return s;
}

// Applies `s` to the view, selects region 1's voxels through the view's actions and checks they
// are `expected` (global voxel indices) as the selection of `out` (the t-SNE dataset).
void selectRegionAndCheck(QObject* view, const Scene& s, const Dataset<Points>& out,
                          const std::vector<std::uint32_t>& expected) {
    const QString e = call<QString>(view, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "a region drawn through the plugin (" + e + ")");
    auto* regionAction = findAction<gui::IntegralAction>(view, "Region");
    auto* selectAction = findAction<gui::TriggerAction>(view, "Select voxels of region");
    check(regionAction && selectAction, "the view's selection actions");
    if (!regionAction || !selectAction) finish();
    regionAction->setValue(1);
    selectAction->trigger();
    waitFor([&] { return !out->getSelection<Points>()->indices.empty(); }, 10000);
    check(sorted(out->getSelection<Points>()->indices) == expected,
          QString("the region's voxels are the t-SNE dataset's selection (%1 of %2 expected)")
              .arg(out->getSelection<Points>()->indices.size()).arg(expected.size()));
}

std::int64_t centreVoxel() { return std::int64_t(kSize / 2) * (1 + kSize + kSize * kSize); }

} // namespace

// ---- end to end with ManiVault's own t-SNE analysis (issue 25) ----

void caseTsne() {
    if (!tsneInstalled()) return;
    Data d = makeData();
    Dataset<Points> out = runTsne(d.volume, 120);
    if (!out.isValid()) finish();
    QObject* view = openView({d.volume, out});
    if (!view) finish();
    const bool shown = waitShown(view);
    check(shown, "the mvr view shows volume + the t-SNE output (" + call<QString>(view, "dataError") + ")");
    const std::vector<float> xy = exportXy(out);
    Scene s = regionAround(d, xy, centreVoxel());
    // The headless side: the volume with the embedding read back from ManiVault.
    const QString e = call<QString>(view, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "the region applies (" + e + ")");
    Scene ref = referenceSceneWith(d, view, xy, {});
    const std::vector<std::uint32_t> expected = voxelsOfRegion(ref, 0);
    check(!expected.empty() && expected.size() < std::size_t(ref.volume->voxelCount()),
          QString("the region classifies %1 voxels (headless, t-SNE embedding)").arg(expected.size()));
    selectRegionAndCheck(view, s, out, expected);
    maybeBreak(ref);
    compareWithHeadless(view, ref, "tsne");
}

// The same on a subset ("object only"): t-SNE of the object's voxels; the rest is background.
void caseTsneSubset() {
    if (!tsneInstalled()) return;
    Data d = makeData();
    const ObjectSubset o = makeObjectSubset(d);
    const std::int64_t n = std::int64_t(kSize) * kSize * kSize;
    Dataset<Points> out = runTsne(o.subset, 120);
    if (!out.isValid()) finish();
    const Dataset<Points> source = out->getSourceDataset<Points>();
    check(source.isValid() && source->getRawDataName() == d.volume->getRawDataName() && !source->isFull(),
          "the t-SNE output's source is the subset \"" + (source.isValid() ? source->getGuiName() : QString("?")) +
              "\" of the volume's data");
    QObject* view = openView({d.volume, out});
    if (!view) finish();
    const bool shown = waitShown(view);
    check(shown, "the mvr view shows volume + the subset's t-SNE output (" + call<QString>(view, "dataError") + ")");
    check(call<int>(view, "maskedVoxels") == int(n - std::int64_t(o.voxels.size())),
          QString("voxels outside the subset are background (%1 masked, %2 expected)")
              .arg(call<int>(view, "maskedVoxels")).arg(n - std::int64_t(o.voxels.size())));
    const std::vector<float> full = o.perVoxel(exportXy(out));
    Scene s = regionAround(d, full, centreVoxel());
    const QString e = call<QString>(view, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "the region applies (" + e + ")");
    Scene ref = referenceSceneWith(d, view, full, o.mask);
    const std::vector<std::uint32_t> expected = voxelsOfRegion(ref, 0);
    check(!expected.empty() && expected.size() < o.voxels.size(),
          QString("the region classifies %1 of the object's %2 voxels (headless, t-SNE embedding)")
              .arg(expected.size()).arg(o.voxels.size()));
    selectRegionAndCheck(view, s, out, expected);
    maybeBreak(ref);
    compareWithHeadless(view, ref, "tsne-subset");
}

namespace {

// Studio's whole main window into outDir()/name (the docs' user-flow pictures).
void grabWindow(const QString& name) {
    QMainWindow* w = Application::getMainWindow();
    waitFor([] { return false; }, 400); // let the docks lay out and repaint
    const QImage shot = w->grab().toImage();
    const QString file = outDir() + "/" + name;
    check(shot.save(file) && distinctColours(shot) > 50,
          QString("the main window (%1x%2) grabbed into %3, not blank").arg(shot.width()).arg(shot.height()).arg(file));
}

// A TF for a first look: k-means (k = 4) of the normalised embedding, one rectangle per cluster
// over its 10th–90th percentiles, distinct colours, translucent.
TransferFunction clusterBoxes(const Embedding& emb) {
    const std::int64_t n = emb.size();
    std::vector<glm::dvec2> p(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) p[std::size_t(i)] = emb.normalized(i);
    constexpr int k = 4;
    std::vector<glm::dvec2> c = {{0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
    std::vector<int> of(std::size_t(n), 0);
    for (int it = 0; it < 20; ++it) {
        std::vector<glm::dvec2> sum(k, glm::dvec2(0.0));
        std::vector<int> cnt(k, 0);
        for (std::size_t i = 0; i < p.size(); ++i) {
            int best = 0;
            for (int j = 1; j < k; ++j)
                if (glm::distance(p[i], c[std::size_t(j)]) < glm::distance(p[i], c[std::size_t(best)])) best = j;
            of[i] = best;
            sum[std::size_t(best)] += p[i];
            ++cnt[std::size_t(best)];
        }
        for (int j = 0; j < k; ++j)
            if (cnt[std::size_t(j)]) c[std::size_t(j)] = sum[std::size_t(j)] / double(cnt[std::size_t(j)]);
    }
    const std::array<std::array<float, 3>, k> colours = {{{0.12f, 0.47f, 0.71f}, {1.f, 0.5f, 0.05f},
                                                          {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f}}};
    TransferFunction tf;
    for (int j = 0; j < k; ++j) {
        std::vector<double> xs, ys;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (of[i] == j) {
                xs.push_back(p[i].x);
                ys.push_back(p[i].y);
            }
        if (xs.size() < 10) continue;
        auto pct = [](std::vector<double> v, double q) {
            std::sort(v.begin(), v.end());
            return v[std::size_t(q * double(v.size() - 1))];
        };
        TfRegion r;
        r.name = "cluster " + std::to_string(j + 1);
        r.rectMin = {pct(xs, 0.1), pct(ys, 0.1)};
        r.rectMax = {pct(xs, 0.9), pct(ys, 0.9)};
        r.color = {colours[std::size_t(j)][0], colours[std::size_t(j)][1], colours[std::size_t(j)][2], 0.35f};
        tf.addRegion(r);
    }
    return tf;
}

} // namespace

// The user flow of docs/manivault.md, with its pictures: a real volume (fmri1, NIfTI) through the
// loader, ManiVault's t-SNE on it, the mvr view on volume + t-SNE output with a first TF.
void caseUserFlow() {
    if (!tsneInstalled()) return;
    QMainWindow* w = Application::getMainWindow();
    w->showNormal();
    w->resize(1400, 860);
    // What File → New project gives: the data hierarchy and the data properties docked on the left.
    mv::projects().newProject(Qt::AlignLeft);
    check(waitFor([] { return mv::projects().hasProject() && mv::plugins().getPluginsByType(plugin::Type::VIEW).size() >= 2; }, 20000),
          "a new project with the data hierarchy and data properties");
    const LoaderRun r = runLoader(fmriDir() + "/volume.nii");
    const QStringList ids = r.loader ? call<QStringList>(r.loader, "createdDatasetIds") : QStringList{};
    check(r.dialog.isEmpty() && ids.size() == 1, "fmri1's volume (NIfTI) loads through \"mvr volume\" (" + r.dialog + ")");
    if (ids.size() != 1) finish();
    Dataset<Points> vol = datasetById(ids[0]);
    vol->getDataHierarchyItem().select();
    grabWindow("flow-1-loaded.png");
    Dataset<Points> out = runTsne(vol, 200);
    if (!out.isValid()) finish();
    out->getDataHierarchyItem().select();
    grabWindow("flow-2-tsne.png");
    plugin::ViewPlugin* v = mv::plugins().requestViewPlugin("mvr Volume View", nullptr, gui::DockAreaFlag::Right, {vol, out});
    check(v != nullptr, "the mvr view opens on volume + t-SNE output");
    if (!v) finish();
    v->loadData({vol, out});
    check(waitShown(v), "the view shows fmri1 (" + call<QString>(v, "dataError") + ")");
    const Scene shown = sceneFromJson(nlohmann::json::parse(call<QString>(v, "sceneJson").toStdString()), "<view>");
    Scene s = shown;
    s.tf = clusterBoxes(Embedding(exportXy(out), "t-SNE"));
    s.settings.mode = RenderMode::Embedded;
    s.settings.background = {0.12f, 0.12f, 0.14f, 1.f};
    s.camera.reset(); // the view frames the volume for its own size (and again after the docks are arranged)
    check(s.tf.regionCount() >= 2, QString("a first TF: %1 regions around the t-SNE clusters").arg(s.tf.regionCount()));
    const QString e = call<QString>(v, "applySceneJson", Q_ARG(QString, QString::fromStdString(sceneToJson(s).dump())));
    check(e.isEmpty(), "the TF applies (" + e + ")");
    check(waitFor([&] { return call<bool>(v, "hasFrame") && !call<bool>(v, "running"); }, 20000), "the view rendered");
    arrangeDocks(w, v);
    grabWindow("flow-3-view.png");
}

} // namespace mvr::mvtest
