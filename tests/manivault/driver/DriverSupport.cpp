// Shared helpers of the `manivault` test cases (see DriverSupport.h).
// glad (through StudioTestUtil.h's render headers) before any Qt GL header.
#include "../../ui/StudioTestUtil.h"

#include "DriverSupport.h"

#include "core/Phantom.h"
#include "core/Scene.h"

#include <Application.h>
#include <CoreInterface.h>
#include <ViewPlugin.h>

#include <nlohmann/json.hpp>

#include <QApplication>
#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QDir>
#include <QMainWindow>
#include <QMessageBox>
#include <QMouseEvent>
#include <QSplitter>
#include <QTimer>

#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <map>
#include <set>

namespace mvr::mvtest {

using namespace mv;

namespace {
int failures = 0;
} // namespace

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



Dataset<Points> makeVolume(const QString& name, std::vector<float> values, int dims, VolumeSize grid, bool props) {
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
    d.volume = makeVolume("phantom", {d.phantom.volume.values().begin(), d.phantom.volume.values().end()}, kDims, d.phantom.volume.size());
    d.embedding = makeEmbedding("phantom embedding", d.volume, d.phantom.embedding.rawCopy());
    return d;
}

// The scene the view should show: the phantom's data as the datasets hold it (every voxel has an
// embedding point, so nothing is masked) with the view's own TF, settings and camera.
Scene referenceScene(const Data& d, QObject* view) {
    Scene s = sceneFromJson(nlohmann::json::parse(call<QString>(view, "sceneJson").toStdString()), "<view>");
    const Volume& pv = d.phantom.volume;
    auto vol = std::make_shared<Volume>(pv.size(), pv.dims(), std::vector<float>(pv.values().begin(), pv.values().end()), "reference");
    s.volume = vol;
    s.embedding = std::make_shared<Embedding>(d.phantom.embedding.rawCopy(), "reference");
    return s;
}

// The same with other data: `xy` one embedding point per voxel, `mask` 1 = background (empty = none).
Scene referenceSceneWith(const Data& d, QObject* view, std::vector<float> xy, std::vector<std::uint8_t> mask) {
    Scene s = referenceScene(d, view);
    auto vol = std::make_shared<Volume>(d.phantom.volume.size(), d.phantom.volume.dims(),
                                        std::vector<float>(d.phantom.volume.values().begin(), d.phantom.volume.values().end()),
                                        "reference");
    if (!mask.empty()) vol->setMask(std::move(mask), "reference");
    s.volume = vol;
    s.embedding = std::make_shared<Embedding>(std::move(xy), "reference");
    return s;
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

ObjectSubset makeObjectSubset(Data& d) {
    ObjectSubset o;
    const std::int64_t n = std::int64_t(kSize) * kSize * kSize;
    o.mask.assign(std::size_t(n), 1);
    for (int z = 0; z < kSize; ++z)
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const double dx = x - 7.5, dy = y - 7.5, dz = z - 7.5;
                if (dx * dx + dy * dy + dz * dz < 6.5 * 6.5) {
                    const auto v = std::uint32_t(x + kSize * (y + kSize * z));
                    o.voxels.push_back(v);
                    o.mask[v] = 0;
                }
            }
    d.volume->setSelectionIndices(o.voxels);
    o.subset = d.volume->createSubsetFromSelection("object", d.volume);
    d.volume->setSelectionIndices({});
    mv::events().notifyDatasetDataSelectionChanged(d.volume);
    std::vector<unsigned int> global;
    o.subset->getGlobalIndices(global);
    check(o.subset->getNumPoints() == o.voxels.size() && std::vector<std::uint32_t>(global.begin(), global.end()) == o.voxels,
          QString("a subset of %1 of the %2 voxels").arg(o.voxels.size()).arg(n));
    return o;
}

std::vector<float> ObjectSubset::perVoxel(const std::vector<float>& xy) const {
    const std::size_t n = mask.size();
    std::vector<float> full(2 * n);
    for (std::size_t v = 0; v < n; ++v) {
        full[2 * v] = xy[0];
        full[2 * v + 1] = xy[1];
    }
    for (std::size_t i = 0; i < voxels.size(); ++i) {
        full[2 * std::size_t(voxels[i])] = xy[2 * i];
        full[2 * std::size_t(voxels[i]) + 1] = xy[2 * i + 1];
    }
    return full;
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

// ---- the loader plugin "mvr volume" (issue 19 item 5) ----

// Loads through the loader as File → Import does (requestPlugin calls its loadData), the files
// passed by MVR_MV_LOADER_* instead of file dialogs. An error dialog is read and closed.
LoaderRun runLoader(const QString& file, const QString& embedding, const QString& mask) {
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

void arrangeDocks(QMainWindow* w, QObject* v) {
    // Readable panels: ADS gives the docked panels their minimum widths; widen the outer columns of
    // the view's dock layout (left: Data, Selection, settings; right: TF editor, material matrix).
    waitFor([&] { return qobject_cast<plugin::ViewPlugin*>(v)->getWidget().width() > 0 && w->isVisible(); }, 5000);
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
            const QSize now = qobject_cast<plugin::ViewPlugin*>(v)->getWidget().size();
            const int attempts = call<int>(v, "renderAttempts");
            stable = (now == last && attempts == lastAttempts && call<bool>(v, "hasFrame")) ? stable + 1 : 0;
            last = now;
            lastAttempts = attempts;
            return stable >= 25; // 25 polls (≥ 0.5 s) without a resize or a new frame
        },
        20000);
    check(settled, "the window and the view settled");
}

} // namespace mvr::mvtest
