// The loader cases of the `manivault` tests ("mvr volume": volumes, scenes, bad files; tests/manivault/README.md).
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
        checkEmbeddingDataset(datasetById(ids[1]), datasetById(ids[0]), femb.rawCopy(), "fmri1");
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

} // namespace mvr::mvtest
