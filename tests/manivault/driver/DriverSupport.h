#pragma once
// Shared helpers of the `manivault` test cases (tests/manivault/README.md): logging and the case's
// verdict, waiting on the event loop, calling the view's invokable methods, the driver's phantom
// datasets, the headless references and the loader runs. The cases live in *Cases.cpp.
#include "core/Phantom.h"
#include "core/Scene.h"
#include "core/Volume.h"

#include <PointData/PointData.h>

#include <QImage>
#include <QMainWindow>
#include <QMetaObject>
#include <QMetaType>
#include <QObject>
#include <QString>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

namespace mvr::mvtest {

// The driver's phantom (kSize³ voxels × kDims) and the view size every image comparison uses.
constexpr int kSize = 16, kDims = 4, kW = 160, kH = 120;

// "[mvr-test] …" lines; check() counts failures; finish() ends Studio with the case's verdict.
void say(const QString& s);
void check(bool ok, const QString& what);
[[noreturn]] void finish();
// Spins the event loop until `pred` or `ms` have passed; no fixed sleeps.
bool waitFor(const std::function<bool()>& pred, int ms);
// MVR_MV_OUT (made if missing): where a case writes its images.
QString outDir();

// One of the view's (or any plugin's) invokable methods, by name.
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

// One of the view's actions (they are its children; the driver links ManiVault's action types).
template <typename A> A* findAction(QObject* view, const QString& text) {
    for (A* a : view->findChildren<A*>())
        if (a->text() == text) return a;
    say("no action \"" + text + "\" in the view");
    return nullptr;
}

struct Data {
    Phantom phantom;
    mv::Dataset<Points> volume, embedding;
};

mv::Dataset<Points> makeVolume(const QString& name, std::vector<float> values, int dims, VolumeSize grid, bool props = true);
mv::Dataset<Points> makeEmbedding(const QString& name, const mv::Dataset<Points>& of, std::vector<float> xy);
// The phantom as a volume dataset and an embedding derived from it.
Data makeData();

// The scene the view should show: the phantom's data with the view's own TF, settings and camera.
Scene referenceScene(const Data& d, QObject* view);
// The same with other data: `xy` one embedding point per voxel, `mask` 1 = background (empty = none).
Scene referenceSceneWith(const Data& d, QObject* view, std::vector<float> xy, std::vector<std::uint8_t> mask);
std::vector<std::uint32_t> sorted(std::vector<std::uint32_t> v);
// Voxels the headless classification assigns to region r (TransferFunction::materialAt), unmasked.
std::vector<std::uint32_t> voxelsOfRegion(const Scene& s, int r);

// The "object" subset of the phantom: the voxels within 6.5 voxels of the centre (1088 of 4096).
struct ObjectSubset {
    std::vector<std::uint32_t> voxels;  // global voxel indices, ascending (the subset's point order)
    std::vector<std::uint8_t> mask;     // per voxel, 1 = outside the subset (background)
    mv::Dataset<Points> subset;         // the subset dataset of the volume
    // One embedding point per voxel from `xy` (one per subset point): outside voxels are placed on
    // the first point (the view's convention: the embedding's bounds are those of the real points).
    std::vector<float> perVoxel(const std::vector<float>& xy) const;
};
ObjectSubset makeObjectSubset(Data& d);

QObject* openView(const mv::Datasets& ds);
bool waitShown(QObject* view);
int distinctColours(const QImage& img);
// Grabs the view and compares it with a headless render of `ref` (≤ 2/255 on ≥ 99.9 % of pixels).
bool compareWithHeadless(QObject* view, const Scene& ref, const QString& name);
// With MVR_MV_BREAK=1 the reference is deliberately wrong (the test must then fail).
void maybeBreak(Scene& ref);
// For a screenshot of Studio's main window: widens the docked columns of the mvr view `v`'s layout
// (left: Data, Selection, settings; right: TF editor, material matrix), shows the settings' first
// tab and waits until the window and the view have settled (checked).
void arrangeDocks(QMainWindow* w, QObject* v);
// The view on the phantom's datasets with the phantom's TF and camera applied.
QObject* openPhantomView(Data& d);

// ---- the loader plugin "mvr volume" ----
struct LoaderRun {
    QObject* loader = nullptr;
    QString dialog; // the error dialog's title and text, if one was shown
};
// Loads through the loader as File → Import does, the files passed by MVR_MV_LOADER_* instead of
// file dialogs. An error dialog is read and closed.
LoaderRun runLoader(const QString& file, const QString& embedding = {}, const QString& mask = {});
QString phantomDir();
QString fmriDir();
std::filesystem::path fsPath(const QString& s);
int datasetCount();
int viewCount();
mv::Dataset<Points> datasetById(const QString& id);
std::vector<float> allValues(const mv::Dataset<Points>& d);
// A loaded volume dataset against mvr's own reader of the same file: sizes, properties, values.
void checkVolumeDataset(const mv::Dataset<Points>& d, const Volume& ref, const QString& what);
void checkEmbeddingDataset(const mv::Dataset<Points>& e, const mv::Dataset<Points>& of,
                           const std::vector<float>& expected, const QString& what);

// ---- the cases (MVR_MV_TEST names one) ----
void caseModes();
void caseTfEdit();
void caseBadData();
void caseProjectSave();
void caseProjectOpen();
void caseSelection();
void caseSubset();
void caseProgress();
void caseScreenshot();
void caseTsne();
void caseTsneSubset();
void caseUserFlow();
void caseLoaderVolume();
void caseLoaderScene();
void caseLoaderBad();

} // namespace mvr::mvtest
