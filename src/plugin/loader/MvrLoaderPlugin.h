#pragma once
// "mvr volume": ManiVault Studio's loader plugin of mvr (File → Import, or the data hierarchy's
// Import menu). Thin: the files are read by mvr's own readers (LoadedFiles: src/core/io and
// loadScene); this class only turns the result into datasets and, for a scene, opens the
// "mvr Volume View" on them with the scene's TF, settings and camera.
//
// Datasets: the volume is a Points dataset, N × D floats, x fastest, with integer properties
// xDim/yDim/zDim, "spacing" and "origin" (lists of 3 numbers) and the dimension names. A mask makes
// a subset of the volume holding the unmasked voxels (the masked ones are left out); the embedding
// (N × 2) becomes a 2-D dataset derived from the volume, or from that subset (then holding the
// unmasked voxels' rows, in voxel order).
//
// Files: a dialog asks for the volume or scene file, then for an optional embedding and mask
// (Cancel = none). Without dialogs (tests, scripts): the environment variables MVR_MV_LOADER_FILE
// (volume or scene.json), MVR_MV_LOADER_EMBEDDING and MVR_MV_LOADER_MASK, or the invokable
// loadFiles / openScene. A file that cannot be loaded shows ManiVault's error dialog with mvr's
// InputError text, and no dataset is left behind.
#include <Dataset.h>
#include <LoaderPlugin.h>
#include <PointData/PointData.h>

#include <QPointer>
#include <QString>
#include <QStringList>

namespace mvr::mvplugin {

struct LoadedFiles;

class MvrLoaderPlugin : public mv::plugin::LoaderPlugin {
    Q_OBJECT
public:
    explicit MvrLoaderPlugin(const mv::plugin::PluginFactory* factory) : LoaderPlugin(factory) {}

    void init() override {}
    void loadData() override;

    // Invokable by name (hosts, the test driver). Each returns the error (empty = loaded) and
    // creates nothing on failure; neither shows a dialog.
    // A volume file with an optional embedding and mask (empty = none).
    Q_INVOKABLE QString loadFiles(const QString& volume, const QString& embedding, const QString& mask);
    // An mvr scene: its datasets, then the mvr Volume View on them with the scene's TF, settings
    // and camera (applied once the view shows the data: see sceneApplied).
    Q_INVOKABLE QString openScene(const QString& sceneFile);
    Q_INVOKABLE QString lastError() const { return lastError_; }
    // GUIDs of the datasets the last successful load created: volume[, subset][, embedding].
    Q_INVOKABLE QStringList createdDatasetIds() const { return created_; }
    // The view openScene opened (null if none), and whether the scene's TF, settings and camera
    // have been applied to it.
    Q_INVOKABLE QObject* sceneView() const { return sceneView_.data(); }
    Q_INVOKABLE bool sceneApplied() const;

private:
    // Turns what was read into datasets; on any failure removes those it made and rethrows.
    void createDatasets(const LoadedFiles& f, mv::Dataset<Points>& volume, mv::Dataset<Points>& embedding);
    void openView(const LoadedFiles& f, const mv::Dataset<Points>& volume, const mv::Dataset<Points>& embedding);

    QString lastError_;
    QStringList created_;
    QPointer<QObject> sceneView_;
};

class MvrLoaderPluginFactory : public mv::plugin::LoaderPluginFactory {
    Q_INTERFACES(mv::plugin::LoaderPluginFactory mv::plugin::PluginFactory)
    Q_OBJECT
    Q_PLUGIN_METADATA(IID "nl.mvr.MvrVolumeLoader" FILE "MvrLoaderPlugin.json")
public:
    QIcon getIcon(const QColor& color = Qt::black) const override;
    mv::plugin::LoaderPlugin* produce() override { return new MvrLoaderPlugin(this); }
    mv::DataTypes supportedDataTypes() const override;
};

} // namespace mvr::mvplugin
