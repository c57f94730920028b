#include "MvrLoaderPlugin.h"

#include "LoadedFiles.h"

#include "core/Error.h"
#include "core/Scene.h"

#include <Application.h>
#include <CoreInterface.h>
#include <ViewPlugin.h>
#include <util/Exception.h>
#include <widgets/FileDialog.h>

#include <nlohmann/json.hpp>

#include <QDebug>
#include <QFileInfo>
#include <QMetaObject>
#include <QVariantList>

#include <filesystem>
#include <memory>
#include <vector>

namespace mvr::mvplugin {

using namespace mv;

namespace {

std::filesystem::path toPath(const QString& s) { return std::filesystem::path(s.toStdString()); }

QVariantList vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

const char* kViewKind = "mvr Volume View";

} // namespace

void MvrLoaderPlugin::loadData() {
    const bool fromEnv = !qEnvironmentVariableIsEmpty("MVR_MV_LOADER_FILE");
    QString file = qEnvironmentVariable("MVR_MV_LOADER_FILE");
    QString embedding, mask;
    if (fromEnv) {
        embedding = qEnvironmentVariable("MVR_MV_LOADER_EMBEDDING");
        mask = qEnvironmentVariable("MVR_MV_LOADER_MASK");
    } else {
        file = AskForFileName("mvr volumes and scenes (*.nii *.nii.gz *.nrrd *.nhdr *.raw *.bin *.json)");
        if (file.isEmpty()) return; // cancelled
        if (!isSceneFile(toPath(file))) {
            const QString dir = QFileInfo(file).absolutePath();
            embedding = gui::FileDialog::getOpenFileName(nullptr, "Optional: the 2-D embedding of " + QFileInfo(file).fileName() +
                                                                      " (Cancel: none)",
                                                         dir, "Embeddings (*.npy *.csv *.f32 *.raw *.bin);;All Files (*)");
            mask = gui::FileDialog::getOpenFileName(nullptr, "Optional: a mask of " + QFileInfo(file).fileName() +
                                                                 ", nonzero = left out (Cancel: none)",
                                                    dir, "Masks (*.npy *.nii *.nii.gz *.nrrd *.nhdr *.raw *.bin);;All Files (*)");
        }
    }
    const QString error = isSceneFile(toPath(file)) ? openScene(file) : loadFiles(file, embedding, mask);
    if (!error.isEmpty()) util::exceptionMessageBox("mvr volume: cannot load " + QFileInfo(file).fileName(), error);
}

QString MvrLoaderPlugin::loadFiles(const QString& volume, const QString& embedding, const QString& mask) {
    lastError_.clear();
    try {
        const LoadedFiles f = readVolumeFiles(toPath(volume), toPath(embedding), toPath(mask));
        Dataset<Points> vol, emb;
        createDatasets(f, vol, emb);
    } catch (const std::exception& e) {
        lastError_ = QString::fromUtf8(e.what());
        qWarning().noquote() << "mvr volume:" << lastError_;
    }
    return lastError_;
}

QString MvrLoaderPlugin::openScene(const QString& sceneFile) {
    lastError_.clear();
    sceneView_ = nullptr;
    try {
        const LoadedFiles f = readSceneFiles(toPath(sceneFile));
        Dataset<Points> vol, emb;
        createDatasets(f, vol, emb);
        openView(f, vol, emb);
    } catch (const std::exception& e) {
        lastError_ = QString::fromUtf8(e.what());
        qWarning().noquote() << "mvr volume:" << lastError_;
    }
    return lastError_;
}

void MvrLoaderPlugin::createDatasets(const LoadedFiles& f, Dataset<Points>& volume, Dataset<Points>& embedding) {
    std::vector<Dataset<DatasetImpl>> made;
    try {
        const Volume& v = *f.volume;
        volume = mv::data().createDataset<Points>("Points", QString::fromStdString(f.volumeName));
        made.push_back(volume);
        volume->setData(v.values().data(), std::size_t(v.voxelCount()), std::size_t(v.dims()));
        std::vector<QString> names;
        for (int k = 0; k < v.dims(); ++k) names.push_back(QString::fromStdString(v.dimensionName(k)));
        volume->setDimensionNames(names);
        volume->setProperty("xDim", v.width());
        volume->setProperty("yDim", v.height());
        volume->setProperty("zDim", v.depth());
        volume->setProperty("spacing", vec3(v.spacing()));
        volume->setProperty("origin", vec3(v.origin()));
        mv::events().notifyDatasetDataChanged(volume);

        Dataset<Points> source = volume;
        std::vector<std::uint32_t> kept; // the subset's voxels (only with a mask)
        if (f.masks()) {
            // The unmasked voxels as a subset; an embedding belongs to it, not to the whole grid.
            kept = f.keptVoxels();
            volume->setSelectionIndices(kept);
            source = volume->createSubsetFromSelection(QString::fromStdString(f.volumeName) + " (unmasked)", volume);
            volume->setSelectionIndices({});
            if (!source.isValid()) throw InputError(f.volumeName, "mask", "a subset of the unmasked voxels", "none made");
            made.push_back(source);
        }
        if (f.embedding) {
            std::vector<float> xy;
            if (f.masks()) {
                const ValueSpan raw = f.embedding->raw();
                xy.reserve(kept.size() * 2);
                for (std::uint32_t i : kept) {
                    xy.push_back(raw[2 * std::size_t(i)]);
                    xy.push_back(raw[2 * std::size_t(i) + 1]);
                }
            } else {
                xy = f.embedding->rawCopy();
            }
            embedding = mv::data().createDerivedDataset<Points>(QString::fromStdString(f.embeddingName), source, source);
            made.push_back(embedding);
            embedding->setData(std::move(xy), 2);
            embedding->setDimensionNames({"x", "y"});
            mv::events().notifyDatasetDataChanged(embedding);
        }
    } catch (...) {
        for (auto it = made.rbegin(); it != made.rend(); ++it)
            if (it->isValid()) mv::data().removeDataset(*it);
        volume = {};
        embedding = {};
        throw;
    }
    created_.clear();
    for (const auto& d : made) created_.push_back(d->getId());
}

void MvrLoaderPlugin::openView(const LoadedFiles& f, const Dataset<Points>& volume, const Dataset<Points>& embedding) {
    Datasets shown{volume};
    if (embedding.isValid()) shown.push_back(embedding);
    plugin::ViewPlugin* view = mv::plugins().getPluginFactory(kViewKind)
                                   ? mv::plugins().requestViewPlugin(kViewKind, nullptr, gui::DockAreaFlag::Right, shown)
                                   : nullptr;
    if (!view) {
        // The datasets are there; only the view is missing (not installed): say so, keep them.
        qWarning().noquote() << "mvr volume: the datasets are loaded, but the" << kViewKind
                             << "plugin is not available to show the scene";
        return;
    }
    // The view applies the scene's TF, settings and camera when it first shows the datasets
    // (its project path): the camera meets the data it was made for, and no one polls.
    const QString json = QString::fromStdString(sceneToJson(*f.scene).dump());
    QString err;
    QMetaObject::invokeMethod(view, "applySceneWithData", Qt::DirectConnection, Q_RETURN_ARG(QString, err), Q_ARG(QString, json));
    if (!err.isEmpty()) util::exceptionMessageBox("mvr volume: the scene's TF and settings could not be applied", err);
    view->loadData(shown); // v1.2's requestViewPlugin does not pass the datasets on
    sceneView_ = view;
}

bool MvrLoaderPlugin::sceneApplied() const {
    QObject* v = sceneView_.data();
    if (!v) return false;
    bool pending = true;
    int revision = 0;
    QMetaObject::invokeMethod(v, "scenePending", Qt::DirectConnection, Q_RETURN_ARG(bool, pending));
    QMetaObject::invokeMethod(v, "dataRevision", Qt::DirectConnection, Q_RETURN_ARG(int, revision));
    return !pending && revision > 0;
}

QIcon MvrLoaderPluginFactory::getIcon(const QColor& color) const {
    return Application::getIconFont("FontAwesome").getIcon("cube", color);
}

DataTypes MvrLoaderPluginFactory::supportedDataTypes() const { return {PointType}; }

} // namespace mvr::mvplugin
