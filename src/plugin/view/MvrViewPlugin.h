#pragma once
// "mvr Volume View": ManiVault Studio's view plugin of mvr. Thin: the view is src/ui's
// VolumeViewWidget on a SceneDocument the plugin owns; the TF editor and the material matrix are
// docked panels; the render settings are actions generated from the settings schema
// (SettingsActions); ManiVault datasets become the scene's volume and embedding in DataBridge.
// Glad (render headers, through VolumeViewWidget.h) is included by the .cpp before Qt's GL headers.
#include "DataBridge.h"
#include "SettingsActions.h"

#include <ViewPlugin.h>

#include <Dataset.h>
#include <ForegroundTask.h>
#include <PointData/PointData.h>
#include <actions/DatasetPickerAction.h>
#include <actions/GroupAction.h>
#include <actions/IntegralAction.h>
#include <actions/StringAction.h>
#include <actions/ToggleAction.h>
#include <actions/TriggerAction.h>

#include <QImage>
#include <QString>

#include <memory>

class QLabel;

namespace mvr {
struct Scene;
}

namespace mvr::ui {
class SceneDocument;
class VolumeViewWidget;
} // namespace mvr::ui

namespace mvr::mvplugin {

class MvrViewPlugin : public mv::plugin::ViewPlugin {
    Q_OBJECT
public:
    explicit MvrViewPlugin(const mv::plugin::PluginFactory* factory);
    ~MvrViewPlugin() override;

    void init() override;
    // [volume] or [volume, embedding] (the data hierarchy's trigger actions, requestViewPlugin).
    void loadData(const mv::Datasets& datasets) override;

    QVariantMap toVariantMap() const override;
    void fromVariantMap(const QVariantMap& variantMap) override;

    // For hosts and the test driver (invokable by name: no type is shared across plugins).
    // The scene's description as mvr scene JSON (TF, camera, settings; no data).
    Q_INVOKABLE QString sceneJson() const;
    // Applies TF, settings and camera of a scene JSON text; returns the error (empty = applied).
    Q_INVOKABLE QString applySceneJson(const QString& json);
    // The same, applied when the view next shows its datasets (as a project's scene is): what a
    // host calls before loadData so that the scene's camera meets the scene's data. Returns the
    // JSON's error (empty = it will be applied); scenePending() is true until it has been.
    Q_INVOKABLE QString applySceneWithData(const QString& json);
    Q_INVOKABLE bool scenePending() const { return !pendingScene_.isEmpty(); }
    // Sets one render setting through its generated action; returns the error shown (empty = ok).
    Q_INVOKABLE QString setSetting(const QString& key, const QString& value);
    // Why the datasets could not be shown (empty = they are).
    Q_INVOKABLE QString dataError() const { return dataError_; }
    // The view's own error (a mode it cannot render, GL); empty when the last frame rendered.
    Q_INVOKABLE QString viewError() const;
    Q_INVOKABLE bool hasFrame() const;
    Q_INVOKABLE int renderAttempts() const;
    // Gives the view a fixed size in pixels (0 = free again).
    Q_INVOKABLE void setViewSize(int width, int height);
    // The view's current image (the frame of the current scene, not a busy indicator over the last one).
    Q_INVOKABLE QImage grabView();
    // The ManiVault task that shows the full-data runs' progress (abort = cancel), and whether a run goes.
    Q_INVOKABLE QObject* progressTask() const;
    Q_INVOKABLE bool running() const;
    Q_INVOKABLE bool sameDataAsPickers() const;
    // Linked selection. Publishes the voxels region `region` (0-based) classifies — unmasked voxels
    // whose embedding position has that material (TransferFunction::materialAt, the last region
    // containing it) — as the volume dataset's selection; returns their number, or -1 (and logs why).
    Q_INVOKABLE int selectRegionVoxels(int region);
    // Voxels masked in the shown scene (outside an embedded subset, and with "Show selection only"
    // the unselected ones), and how often the scene was rebuilt from the datasets / re-masked:
    // conditions for the test driver to wait on.
    Q_INVOKABLE int maskedVoxels() const;
    Q_INVOKABLE int dataRevision() const { return dataRevision_; }
    // The GUIDs of the shown volume and embedding datasets.
    Q_INVOKABLE QStringList datasetIds() const;

private:
    void scheduleRebuild();
    void rebuild(); // datasets → scene
    // The TF, settings and camera of a scene JSON (a project's, or applySceneJson's) into `into`.
    static void takeViewState(Scene& into, const QString& json, const char* source);
    void scheduleSelectionUpdate();
    // Shows base_ (the bridged datasets) with the selection mask of "Show selection only".
    void showData(const std::vector<std::uint32_t>& selection);
    void showDataError(const QString& text);
    std::vector<std::uint32_t> currentSelection() const;

    std::unique_ptr<ui::SceneDocument> doc_;
    ui::VolumeViewWidget* view_ = nullptr;
    QLabel* message_ = nullptr;
    SettingsActions* settings_ = nullptr;
    mv::gui::GroupAction dataGroup_;
    mv::gui::DatasetPickerAction volumePicker_;
    mv::gui::DatasetPickerAction embeddingPicker_;
    mv::gui::IntegralAction gridW_, gridH_, gridZ_;
    mv::gui::StringAction dataStatus_;
    mv::gui::GroupAction selectionGroup_;
    mv::gui::IntegralAction selectionRegion_; // 1-based, follows the TF editor's selected region
    mv::gui::TriggerAction selectRegionAction_;
    mv::gui::ToggleAction showSelectionOnly_;
    mv::gui::StringAction selectionStatus_;
    BridgedData base_; // the datasets as bridged (subset mask only)
    int dataRevision_ = 0;
    bool selectionQueued_ = false;
    bool selectionMasked_ = false; // the shown volume masks the unselected voxels
    mv::Dataset<Points> volume_, embedding_;
    mv::ForegroundTask* task_ = nullptr;
    QString dataError_;
    QString pendingScene_; // from a project, applied once its datasets are shown
    bool rebuildQueued_ = false;
    QString shownKey_; // which datasets the scene holds
};

class MvrViewPluginFactory : public mv::plugin::ViewPluginFactory {
    Q_INTERFACES(mv::plugin::ViewPluginFactory mv::plugin::PluginFactory)
    Q_OBJECT
    Q_PLUGIN_METADATA(IID "nl.mvr.MvrVolumeView" FILE "MvrViewPlugin.json")
public:
    MvrViewPluginFactory();
    QIcon getIcon(const QColor& color = Qt::black) const override;
    mv::plugin::ViewPlugin* produce() override;
    mv::DataTypes supportedDataTypes() const override;
    mv::gui::PluginTriggerActions getPluginTriggerActions(const mv::Datasets& datasets) const override;
};

} // namespace mvr::mvplugin
