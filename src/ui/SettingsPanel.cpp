#include "ui/SettingsPanel.h"

#include "core/Error.h"
#include "core/SettingsSchema.h"
#include "ui/FullDataSettingsGroup.h"
#include "ui/QtConvert.h"
#include "ui/SceneDocument.h"
#include "ui/SettingsForm.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>

namespace mvr::ui {

SettingsPanel::SettingsPanel(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(4, 4, 4, 4);
    dataset_ = new QLabel(this);
    dataset_->setWordWrap(true);
    root->addWidget(dataset_);
    // Every group of the schema but the full-data search, which has a collapsible group of its own.
    std::vector<std::string_view> groups = settingGroups();
    groups.erase(std::remove(groups.begin(), groups.end(), FullDataSettingsGroup::kGroup), groups.end());
    form_ = new SettingsForm(groups, this);
    root->addWidget(form_);
    fullData_ = new FullDataSettingsGroup(this);
    root->addWidget(fullData_);
    error_ = new QLabel(this);
    error_->setWordWrap(true);
    error_->setStyleSheet(QStringLiteral("color: #b00020"));
    error_->hide();
    root->addWidget(error_);
    root->addStretch(1);

    connect(form_, &SettingsForm::edited, this, [this](const QString& key, const SettingsForm::Edit& apply) {
        RenderSettings s = doc_->scene().settings;
        apply(s);
        // Keep min ≤ max: moving one end past the other drags the other along.
        for (int a = 0; a < 3; ++a) {
            if (key == QLatin1String("clip_min")) s.clipMax[a] = std::max(s.clipMax[a], s.clipMin[a]);
            if (key == QLatin1String("clip_max")) s.clipMin[a] = std::min(s.clipMin[a], s.clipMax[a]);
        }
        write(s);
    });
    connect(fullData_, &FullDataSettingsGroup::edited, this, [this](const FullDataSettingsGroup::Edit& apply) {
        RenderSettings s = doc_->scene().settings;
        apply(s);
        write(s);
    });
    connect(doc_, &SceneDocument::settingsChanged, this, &SettingsPanel::refresh);
    connect(doc_, &SceneDocument::dataChanged, this, &SettingsPanel::refreshDataset);
    refreshDataset();
    refresh();
}

QComboBox* SettingsPanel::modeBox() const { return form_->control<QComboBox>("mode"); }
QDoubleSpinBox* SettingsPanel::stepBox() const { return form_->control<QDoubleSpinBox>("step_size"); }
QDoubleSpinBox* SettingsPanel::clipMinBox(int axis) const { return form_->component("clip_min", axis); }
QDoubleSpinBox* SettingsPanel::clipMaxBox(int axis) const { return form_->component("clip_max", axis); }
QDoubleSpinBox* SettingsPanel::ertBox() const { return form_->control<QDoubleSpinBox>("ert_threshold"); }
QCheckBox* SettingsPanel::shadingBox() const { return form_->control<QCheckBox>("shading"); }
QCheckBox* SettingsPanel::clutterBox() const { return form_->control<QCheckBox>("clutter_removal"); }
QComboBox* SettingsPanel::mipDimensionBox() const { return form_->control<QComboBox>("mip_dimension"); }
QCheckBox* SettingsPanel::emptySpaceBox() const { return form_->control<QCheckBox>("empty_space_skipping"); }
QToolButton* SettingsPanel::backgroundButton() const { return form_->control<QToolButton>("background"); }

void SettingsPanel::write(RenderSettings s) {
    try {
        doc_->setSettings(s);
        error_->hide();
    } catch (const InputError& e) {
        error_->setText(QString::fromStdString(e.what()));
        error_->show();
        refresh(); // the controls go back to what the scene holds
    }
}

void SettingsPanel::refreshDataset() {
    const Scene& sc = doc_->scene();
    std::vector<std::string> names;
    if (sc.volume) {
        const Volume& v = *sc.volume;
        dataset_->setText(tr("Dataset: %1 · %2×%3×%4 · D %5")
                              .arg(sc.name.empty() ? tr("(unnamed)") : qstr(sc.name))
                              .arg(v.width())
                              .arg(v.height())
                              .arg(v.depth())
                              .arg(v.dims()));
        for (int k = 0; k < v.dims(); ++k) names.push_back(v.dimensionName(k));
    } else {
        dataset_->setText(tr("Dataset: (no data loaded)"));
    }
    form_->setDimensionNames(names);
    refresh();
}

void SettingsPanel::refresh() {
    const RenderSettings& s = doc_->scene().settings;
    form_->setSettings(s);
    fullData_->setSettings(s);
}

RenderSettings SettingsPanel::panelState() const {
    RenderSettings s = form_->state(doc_->scene().settings);
    s.fullData = fullData_->state(s.fullData);
    return s;
}

} // namespace mvr::ui
