// glad (through the render headers in VolumeViewWidget.h) before any Qt GL header.
#include "ui/VolumeViewWidget.h"

#include "MvrViewPlugin.h"

#include "DataBridge.h"

#include "core/Error.h"
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "core/derived/VoxelTables.h"
#include "ui/MaterialMatrixWidget.h"
#include "ui/SceneDocument.h"
#include "ui/TfCanvas.h"
#include "ui/TfEditorWidget.h"

#include <Application.h>
#include <CoreInterface.h>
#include <actions/PluginTriggerAction.h>
#include <actions/WidgetAction.h>

#include <nlohmann/json.hpp>

#include <QLabel>
#include <QScrollArea>
#include <QTimer>
#include <QVBoxLayout>

#include <functional>
#include <utility>

namespace mvr::mvplugin {

using namespace mv;
using namespace mv::gui;

namespace {

// A docked panel whose widget is one of src/ui's editors (each widget a view of the document).
class EditorAction : public WidgetAction {
public:
    using Make = std::function<QWidget*(QWidget* parent)>;
    EditorAction(QObject* parent, const QString& title, Make make) : WidgetAction(parent, title), make_(std::move(make)) {}

protected:
    QWidget* getWidget(QWidget* parent, const std::int32_t& /*widgetFlags*/) override { return make_(parent); }

private:
    Make make_;
};

QString datasetKey(const Dataset<Points>& d) { return d.isValid() ? d->getId() : QString(); }

} // namespace

MvrViewPlugin::MvrViewPlugin(const plugin::PluginFactory* factory)
    : ViewPlugin(factory),
      doc_(std::make_unique<ui::SceneDocument>()),
      dataGroup_(this, "Data", true),
      volumePicker_(this, "Volume"),
      embeddingPicker_(this, "Embedding"),
      gridW_(this, "Grid W", 0, Volume::kMaxExtent, 0),
      gridH_(this, "Grid H", 0, Volume::kMaxExtent, 0),
      gridZ_(this, "Grid Z", 0, Volume::kMaxExtent, 0),
      dataStatus_(this, "Status"),
      selectionGroup_(this, "Selection", true),
      selectionRegion_(this, "Region", 1, TransferFunction::kMaxRegions, 1),
      selectRegionAction_(this, "Select voxels of region"),
      showSelectionOnly_(this, "Show selection only", false),
      selectionStatus_(this, "Selected") {
    auto isPoints = [](Dataset<DatasetImpl> d) { return d.isValid() && d->getDataType() == PointType; };
    volumePicker_.setFilterFunction(isPoints);
    embeddingPicker_.setFilterFunction(
        [isPoints](Dataset<DatasetImpl> d) { return isPoints(d) && Dataset<Points>(d)->getNumDimensions() == 2; });
    volumePicker_.setToolTip("A Points dataset with one point per voxel (x fastest), grid in xDim/yDim/zDim");
    embeddingPicker_.setToolTip("A 2-D Points dataset: the t-SNE/UMAP embedding of the volume or of a subset of it");
    for (IntegralAction* a : {&gridW_, &gridH_, &gridZ_})
        a->setToolTip("The grid, when the volume dataset has no xDim/yDim/zDim properties (W·H·Z must be N)");
    dataStatus_.setEnabled(false);
    dataGroup_.addAction(&volumePicker_);
    dataGroup_.addAction(&embeddingPicker_);
    dataGroup_.addAction(&gridW_);
    dataGroup_.addAction(&gridH_);
    dataGroup_.addAction(&gridZ_);
    dataGroup_.addAction(&dataStatus_);

    // Linked selection: a region's voxels become the volume dataset's selection (shared with the
    // embedding and every other view of it); a selection made elsewhere masks the rest when
    // "Show selection only" is on (an empty selection masks nothing).
    selectionRegion_.setToolTip("The TF region (1 = first) whose voxels \"Select voxels of region\" selects; "
                                "follows the region selected in the TF editor");
    selectRegionAction_.setToolTip("Select the voxels this region classifies (their embedding position has its "
                                   "material) in the volume dataset, and so in every linked view");
    showSelectionOnly_.setToolTip("Render only the selected voxels (the others as background); with an empty "
                                  "selection everything is shown");
    selectionStatus_.setEnabled(false);
    selectionGroup_.addAction(&selectionRegion_);
    selectionGroup_.addAction(&selectRegionAction_);
    selectionGroup_.addAction(&showSelectionOnly_);
    selectionGroup_.addAction(&selectionStatus_);
    connect(&selectRegionAction_, &TriggerAction::triggered, this,
            [this] { selectRegionVoxels(selectionRegion_.getValue() - 1); });
    connect(&showSelectionOnly_, &ToggleAction::toggled, this, [this](bool) { scheduleSelectionUpdate(); });
    connect(&volume_, &Dataset<Points>::dataSelectionChanged, this, [this] { scheduleSelectionUpdate(); });
    connect(&embedding_, &Dataset<Points>::dataSelectionChanged, this, [this] { scheduleSelectionUpdate(); });

    connect(&volumePicker_, &DatasetPickerAction::datasetPicked, this, [this](Dataset<DatasetImpl> d) {
        volume_ = d;
        scheduleRebuild();
    });
    connect(&embeddingPicker_, &DatasetPickerAction::datasetPicked, this, [this](Dataset<DatasetImpl> d) {
        embedding_ = d;
        scheduleRebuild();
    });
    for (IntegralAction* a : {&gridW_, &gridH_, &gridZ_})
        connect(a, &IntegralAction::valueChanged, this, [this](std::int32_t) { scheduleRebuild(); });
    // A re-run t-SNE (or any new values) re-classifies without a reload.
    connect(&volume_, &Dataset<Points>::dataChanged, this, [this] {
        shownKey_.clear();
        scheduleRebuild();
    });
    connect(&embedding_, &Dataset<Points>::dataChanged, this, [this] {
        shownKey_.clear();
        scheduleRebuild();
    });
    connect(&volume_, &Dataset<Points>::aboutToBeRemoved, this, [this] {
        volume_ = Dataset<Points>();
        scheduleRebuild();
    });
    connect(&embedding_, &Dataset<Points>::aboutToBeRemoved, this, [this] {
        embedding_ = Dataset<Points>();
        scheduleRebuild();
    });
}

MvrViewPlugin::~MvrViewPlugin() = default;

void MvrViewPlugin::init() {
    QWidget& w = getWidget();
    auto* layout = new QVBoxLayout(&w);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    message_ = new QLabel(&w);
    message_->setWordWrap(true);
    message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    message_->setStyleSheet("QLabel { color: #ffe0e0; background: #600010; padding: 6px; }");
    message_->hide();
    layout->addWidget(message_);
    view_ = new ui::VolumeViewWidget(doc_.get(), &w);
    view_->setHoverToolTip(true); // the hover read-out (no status bar of its own)
    layout->addWidget(view_, 1);

    settings_ = new SettingsActions(this, doc_.get());
    auto* tfAction = new EditorAction(this, "Transfer function", [this](QWidget* parent) {
        // In a scroll area, as in mvr-studio's dock: the canvas (the main work surface) then takes
        // the panel's width and the controls below it scroll instead of squeezing it.
        auto* scroll = new QScrollArea(parent);
        scroll->setWidgetResizable(true);
        scroll->setFrameShape(QFrame::NoFrame);
        auto* editor = new ui::TfEditorWidget(doc_.get(), scroll);
        scroll->setWidget(editor);
        connect(editor->canvas(), &ui::TfCanvas::selectionChanged, this, [this](int region) {
            if (region >= 0) selectionRegion_.setValue(region + 1);
        });
        return static_cast<QWidget*>(scroll);
    });
    auto* materialAction = new EditorAction(
        this, "Material matrix", [this](QWidget* parent) { return new ui::MaterialMatrixWidget(doc_.get(), parent); });
    // Docked panels (none auto-hidden: ADS 4.3.1 in v1.2 crashes docking next to an auto-hidden one).
    addDockingAction(&dataGroup_, nullptr, DockAreaFlag::Left, false, AutoHideLocation::Left, QSize(256, 160));
    addDockingAction(tfAction, nullptr, DockAreaFlag::Right, false, AutoHideLocation::Right, QSize(320, 320));
    addDockingAction(materialAction, tfAction, DockAreaFlag::Bottom, false, AutoHideLocation::Right, QSize(256, 200));
    addDockingAction(&selectionGroup_, &dataGroup_, DockAreaFlag::Bottom, false, AutoHideLocation::Left,
                     QSize(256, 120));
    // The settings groups as tabs of one panel below Data and Selection (seven stacked panels would
    // leave each a few pixels high).
    GroupAction* firstGroup = nullptr;
    for (GroupAction* g : settings_->groups()) {
        if (!firstGroup)
            addDockingAction(g, &selectionGroup_, DockAreaFlag::Bottom, false, AutoHideLocation::Left, QSize(256, 320));
        else
            addDockingAction(g, firstGroup, DockAreaFlag::Center, false, AutoHideLocation::Left, QSize(256, 320));
        if (!firstGroup) firstGroup = g;
    }

    // Camera: fit and the named views of mvr-studio's View menu (Camera.h ViewPreset).
    auto* cameraGroup = new GroupAction(this, "Camera", true);
    auto* fit = new TriggerAction(this, "Fit volume");
    connect(fit, &TriggerAction::triggered, view_, &ui::VolumeViewWidget::fitCamera);
    cameraGroup->addAction(fit);
    for (ViewPreset p : kViewPresets) {
        auto* a = new TriggerAction(this, QString("View from ") + QString::fromUtf8(viewPresetName(p).data(),
                                                                               qsizetype(viewPresetName(p).size())));
        connect(a, &TriggerAction::triggered, view_, [this, p] { view_->setViewPreset(p); });
        cameraGroup->addAction(a);
    }
    addDockingAction(cameraGroup, &selectionGroup_, DockAreaFlag::Bottom, false, AutoHideLocation::Left,
                     QSize(256, 120));

    // Progress of index builds and full-data runs: a ManiVault task on the view, abort = cancel.
    task_ = new ForegroundTask(this, "mvr render");
    task_->setMayKill(true);
    setProgressTask(task_);
    connect(view_, &ui::VolumeViewWidget::runningChanged, this, [this](bool running) {
        if (running)
            task_->setRunning();
        else if (task_->isAboutToBeAborted() || task_->isAborting())
            task_->setAborted(); // the run stopped because the task was aborted (the partial image stays)
        else
            task_->setFinished();
    });
    connect(view_, &ui::VolumeViewWidget::progressChanged, this, [this](double f, const QString& stage) {
        task_->setProgress(float(f), stage);
    });
    connect(task_, &Task::requestAbort, view_, &ui::VolumeViewWidget::cancelRun);
    rebuild();
}

void MvrViewPlugin::loadData(const Datasets& datasets) {
    if (datasets.isEmpty()) return;
    // [volume, embedding], or one dataset: a 2-D one derived from something is an embedding of
    // its source, anything else is a volume.
    Dataset<Points> first = datasets[0];
    if (datasets.size() >= 2) {
        volumePicker_.setCurrentDataset(datasets[0]);
        embeddingPicker_.setCurrentDataset(datasets[1]);
        volume_ = datasets[0];
        embedding_ = datasets[1];
    } else if (first.isValid() && first->getNumDimensions() == 2 && first->isDerivedData()) {
        Dataset<Points> src = first->getSourceDataset<Points>();
        volumePicker_.setCurrentDataset(src);
        embeddingPicker_.setCurrentDataset(first);
        volume_ = src;
        embedding_ = first;
    } else {
        volumePicker_.setCurrentDataset(first);
        volume_ = first;
        // The embedding: the first 2-D dataset derived from the volume, if there is one.
        for (const Dataset<DatasetImpl>& d : mv::data().getAllDatasets({PointType})) {
            Dataset<Points> p = d;
            if (p.isValid() && p->isDerivedData() && p->getNumDimensions() == 2 &&
                p->getSourceDataset<Points>()->getRawDataName() == first->getRawDataName()) {
                embeddingPicker_.setCurrentDataset(p);
                embedding_ = p;
                break;
            }
        }
    }
    scheduleRebuild();
}

void MvrViewPlugin::scheduleRebuild() {
    if (rebuildQueued_) return;
    rebuildQueued_ = true;
    QTimer::singleShot(0, this, [this] {
        rebuildQueued_ = false;
        rebuild();
    });
}

void MvrViewPlugin::showDataError(const QString& text) {
    dataError_ = text;
    dataStatus_.setString(text.isEmpty() ? QString("shown") : text);
    if (message_) {
        message_->setText(text);
        message_->setVisible(!text.isEmpty());
    }
    if (!text.isEmpty() && !text.startsWith("Pick a volume")) qWarning().noquote() << "mvr Volume View:" << text;
}

void MvrViewPlugin::takeViewState(Scene& into, const QString& json, const char* source) {
    const Scene p = sceneFromJson(nlohmann::json::parse(json.toStdString()), source);
    into.tf = p.tf;
    into.settings = p.settings;
    into.camera = p.camera;
}

void MvrViewPlugin::rebuild() {
    if (!view_) return; // before init()
    const QString key = datasetKey(volume_) + "|" + datasetKey(embedding_) + "|" + QString::number(gridW_.getValue()) +
                        "x" + QString::number(gridH_.getValue()) + "x" + QString::number(gridZ_.getValue());
    if (key == shownKey_ && pendingScene_.isEmpty()) return;
    try {
        if (!volume_.isValid() && !embedding_.isValid()) {
            doc_->setScene(Scene{});
            base_ = BridgedData{};
            shownKey_ = key;
            showDataError("Pick a volume and its 2-D embedding (Data panel), or open the view from the data "
                          "hierarchy's context menu.");
            return;
        }
        base_ = bridgeDatasets(volume_, embedding_,
                               VolumeSize{gridW_.getValue(), gridH_.getValue(), gridZ_.getValue()});
        showData(currentSelection());
        shownKey_ = key;
        showDataError({});
    } catch (const std::exception& e) { // InputError (bad data) or a JSON error: shown, never thrown at Studio
        shownKey_ = key;
        base_ = BridgedData{};
        doc_->setScene(Scene{});
        showDataError(QString::fromUtf8(e.what()));
    }
}

std::vector<std::uint32_t> MvrViewPlugin::currentSelection() const {
    if (!volume_.isValid()) return {};
    return volume_->getSelection<Points>()->indices; // global indices = voxel indices (a full volume)
}

void MvrViewPlugin::showData(const std::vector<std::uint32_t>& sel) {
    const Scene& cur = doc_->scene();
    Scene s;
    s.name = volume_->getGuiName().toStdString();
    s.tf = cur.tf;
    s.settings = cur.settings;
    if (cur.volume && cur.volume->size() == base_.volume->size()) s.camera = cur.camera;
    if (s.settings.mipDimension >= base_.volume->dims()) s.settings.mipDimension = 0;
    s.volume = base_.volume;
    selectionMasked_ = showSelectionOnly_.isChecked() && !sel.empty();
    if (selectionMasked_) {
        // Unselected voxels become background too (on top of the subset's mask).
        const std::int64_t n = base_.volume->voxelCount();
        std::vector<std::uint8_t> mask(std::size_t(n), 1);
        for (std::uint32_t v : sel)
            if (std::int64_t(v) < n) mask[v] = 0;
        if (base_.volume->hasMask())
            for (std::int64_t v = 0; v < n; ++v) mask[std::size_t(v)] |= base_.volume->mask()[std::size_t(v)];
        auto masked = std::make_shared<Volume>(*base_.volume);
        masked->setMask(std::move(mask), "selection");
        s.volume = std::move(masked);
    }
    s.embedding = base_.embedding;
    if (!pendingScene_.isEmpty()) {
        const QString json = std::exchange(pendingScene_, QString()); // a bad one is reported once, not retried
        takeViewState(s, json, "<project>");
    }
    doc_->setScene(std::move(s));
    ++dataRevision_;
    selectionStatus_.setString(QString("%1 voxel(s)%2")
                                   .arg(sel.size())
                                   .arg(selectionMasked_ ? QString(", the rest hidden") : QString()));
}

void MvrViewPlugin::scheduleSelectionUpdate() {
    if (selectionQueued_) return;
    selectionQueued_ = true;
    QTimer::singleShot(0, this, [this] {
        selectionQueued_ = false;
        if (!base_.volume || !view_) return;
        const std::vector<std::uint32_t> sel = currentSelection(); // fetched once per event
        const bool wantMask = showSelectionOnly_.isChecked() && !sel.empty();
        if (!wantMask && !selectionMasked_) { // nothing shown changes
            selectionStatus_.setString(QString("%1 voxel(s)").arg(sel.size()));
            return;
        }
        try {
            showData(sel);
        } catch (const std::exception& e) {
            showDataError(QString::fromUtf8(e.what()));
        }
    });
}

int MvrViewPlugin::selectRegionVoxels(int region) {
    const Scene& s = doc_->scene();
    if (!base_.volume || !s.embedding || !volume_.isValid()) {
        qWarning() << "mvr Volume View: no data to select voxels of";
        return -1;
    }
    if (region < 0 || region >= s.tf.regionCount()) {
        qWarning().noquote() << "mvr Volume View: there is no region" << region + 1 << "(the TF has"
                             << s.tf.regionCount() << "regions)";
        return -1;
    }
    // The classification the material modes draw: the rasterised material IDs at each voxel's
    // embedding position (masked voxels are air, 0).
    const std::vector<std::uint8_t> ids = materialVolume(*base_.volume, *s.embedding, rasterizeMaterialIds(s.tf));
    std::vector<std::uint32_t> indices;
    for (std::size_t v = 0; v < ids.size(); ++v)
        if (ids[v] == region + 1) indices.push_back(std::uint32_t(v));
    const int count = int(indices.size());
    // As the Scatterplot plugin does: global indices on the source, then notify it.
    Dataset<Points> source = volume_->getSourceDataset<Points>();
    source->setSelectionIndices(indices);
    mv::events().notifyDatasetDataSelectionChanged(source);
    return count;
}

QStringList MvrViewPlugin::datasetIds() const { return {datasetKey(volume_), datasetKey(embedding_)}; }

int MvrViewPlugin::maskedVoxels() const {
    const Scene& s = doc_->scene();
    return s.volume ? int(s.volume->maskedCount()) : -1;
}

QString MvrViewPlugin::sceneJson() const { return QString::fromStdString(sceneToJson(doc_->scene()).dump(1)); }

QString MvrViewPlugin::applySceneJson(const QString& json) {
    try {
        Scene s = doc_->scene();
        takeViewState(s, json, "<applySceneJson>");
        doc_->setScene(std::move(s));
        return {};
    } catch (const std::exception& e) {
        return QString::fromUtf8(e.what());
    }
}

QString MvrViewPlugin::applySceneWithData(const QString& json) {
    try {
        Scene check;
        takeViewState(check, json, "<applySceneWithData>"); // refused now, not at the next rebuild
    } catch (const std::exception& e) {
        return QString::fromUtf8(e.what());
    }
    pendingScene_ = json;
    scheduleRebuild();
    return {};
}

QString MvrViewPlugin::setSetting(const QString& key, const QString& value) {
    return settings_ ? settings_->setFromText(key, value) : QString("not initialised");
}

QString MvrViewPlugin::viewError() const { return view_ ? view_->errorText() : QString("not initialised"); }
bool MvrViewPlugin::hasFrame() const { return view_ && view_->hasFrame(); }
int MvrViewPlugin::renderAttempts() const { return view_ ? view_->renderAttempts() : 0; }

void MvrViewPlugin::setViewSize(int width, int height) {
    if (!view_) return;
    if (width > 0 && height > 0) {
        view_->setMinimumSize(width, height);
        view_->setFixedSize(width, height);
    } else {
        view_->setMinimumSize(200, 200);
        view_->setMaximumSize(QWIDGETSIZE_MAX, QWIDGETSIZE_MAX);
    }
}

QImage MvrViewPlugin::grabView() {
    if (!view_) return {};
    QImage img = view_->grabFramebuffer();
    // A mode whose first frame builds tables paints its busy indicator over the held image first
    // and renders the frame in the next paint: grab until that frame is there (VolumeViewWidget.h).
    for (int i = 0; i < 20 && !view_->busyText().isEmpty(); ++i) img = view_->grabFramebuffer();
    return img;
}

QObject* MvrViewPlugin::progressTask() const { return task_; }

bool MvrViewPlugin::running() const { return view_ && view_->isRunning(); }

bool MvrViewPlugin::sameDataAsPickers() const {
    return datasetKey(volume_) == volumePicker_.getCurrentDatasetId() &&
           datasetKey(embedding_) == embeddingPicker_.getCurrentDatasetId();
}

QVariantMap MvrViewPlugin::toVariantMap() const {
    QVariantMap m = ViewPlugin::toVariantMap();
    volumePicker_.insertIntoVariantMap(m);
    embeddingPicker_.insertIntoVariantMap(m);
    gridW_.insertIntoVariantMap(m);
    gridH_.insertIntoVariantMap(m);
    gridZ_.insertIntoVariantMap(m);
    selectionRegion_.insertIntoVariantMap(m);
    showSelectionOnly_.insertIntoVariantMap(m);
    // TF, settings and camera as mvr's scene JSON (the same text a scene.json holds, minus data).
    m["mvrScene"] = sceneJson();
    return m;
}

void MvrViewPlugin::fromVariantMap(const QVariantMap& m) {
    ViewPlugin::fromVariantMap(m);
    mv::util::variantMapMustContain(m, "mvrScene");
    pendingScene_ = m["mvrScene"].toString();
    gridW_.fromParentVariantMap(m);
    gridH_.fromParentVariantMap(m);
    gridZ_.fromParentVariantMap(m);
    if (m.contains(selectionRegion_.getSerializationName())) selectionRegion_.fromParentVariantMap(m);
    if (m.contains(showSelectionOnly_.getSerializationName())) showSelectionOnly_.fromParentVariantMap(m);
    volumePicker_.fromParentVariantMap(m);
    embeddingPicker_.fromParentVariantMap(m);
    volume_ = volumePicker_.getCurrentDataset();
    embedding_ = embeddingPicker_.getCurrentDataset();
    shownKey_.clear();
    scheduleRebuild();
}

// ---- factory ----

MvrViewPluginFactory::MvrViewPluginFactory() = default;

QIcon MvrViewPluginFactory::getIcon(const QColor& color) const {
    return Application::getIconFont("FontAwesome").getIcon("cube", color);
}

plugin::ViewPlugin* MvrViewPluginFactory::produce() {
    // mvr's view needs OpenGL 4.5 core; the widget asks for it itself (Studio's default is 3.3).
    return new MvrViewPlugin(this);
}

DataTypes MvrViewPluginFactory::supportedDataTypes() const { return {PointType}; }

PluginTriggerActions MvrViewPluginFactory::getPluginTriggerActions(const Datasets& datasets) const {
    PluginTriggerActions actions;
    if (datasets.isEmpty() || !PluginFactory::areAllDatasetsOfTheSameType(datasets, PointType)) return actions;
    auto* self = const_cast<MvrViewPluginFactory*>(this);
    // v1.2's requestViewPlugin does not pass the datasets on: load them into the new view here.
    auto open = [this](const Datasets& ds) {
        if (plugin::ViewPlugin* v = mv::plugins().requestViewPlugin(getKind(), nullptr, DockAreaFlag::Right, ds))
            v->loadData(ds);
    };
    if (datasets.size() == 1) {
        actions << new PluginTriggerAction(self, this, "mvr Volume View", "Show the volume (and its embedding) in mvr",
                                           getIcon(), [open, datasets](PluginTriggerAction&) { open(datasets); });
    } else if (datasets.size() == 2) {
        actions << new PluginTriggerAction(self, this, "mvr Volume View (volume + embedding)",
                                           "Show the first dataset as the volume, classified by the second (2-D)",
                                           getIcon(), [open, datasets](PluginTriggerAction&) { open(datasets); });
    }
    return actions;
}

} // namespace mvr::mvplugin
