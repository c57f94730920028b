#include "ui/FullDataSettingsGroup.h"

#include "ui/SettingsForm.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

namespace mvr::ui {

FullDataSettingsGroup::FullDataSettingsGroup(QWidget* parent) : QWidget(parent) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(0, 0, 0, 0);
    header_ = new QToolButton(this);
    header_->setText(QString::fromUtf8(kGroup.data(), qsizetype(kGroup.size())));
    header_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    header_->setCheckable(true);
    header_->setAutoRaise(true);
    root->addWidget(header_);
    body_ = new QWidget(this);
    root->addWidget(body_);
    auto* bodyLayout = new QVBoxLayout(body_);
    bodyLayout->setContentsMargins(12, 0, 0, 0);

    auto* presets = new QHBoxLayout;
    presets->addWidget(new QLabel(tr("Preset"), body_));
    reference_ = new QPushButton(tr("reference"), body_);
    reference_->setToolTip(tr("The reference plugin's parameters and search (hnswlib M 16, efC 32, ef 8, k 1, "
                              "no skipping, hnswlib's own searchKnn)"));
    defaults_ = new QPushButton(tr("default"), body_);
    defaults_->setToolTip(tr("mvr's defaults, chosen by the run-time-vs-error benchmark"));
    presets->addWidget(reference_);
    presets->addWidget(defaults_);
    bodyLayout->addLayout(presets);
    form_ = new SettingsForm({kGroup}, body_);
    bodyLayout->addWidget(form_);

    connect(header_, &QToolButton::toggled, this, &FullDataSettingsGroup::setExpanded);
    connect(form_, &SettingsForm::edited, this,
            [this](const QString&, const SettingsForm::Edit& apply) { emit edited(apply); });
    connect(reference_, &QPushButton::clicked, this, [this] {
        emit edited([](RenderSettings& s) { s.fullData = applyPreset(FullDataParams::reference(), s.fullData); });
    });
    connect(defaults_, &QPushButton::clicked, this, [this] {
        emit edited([](RenderSettings& s) { s.fullData = applyPreset(FullDataParams::defaults(), s.fullData); });
    });
    setExpanded(true);
}

FullDataParams FullDataSettingsGroup::applyPreset(const FullDataParams& preset, const FullDataParams& current) {
    FullDataParams p = preset;
    p.indexCache = current.indexCache;
    p.memoryBudgetMB = current.memoryBudgetMB;
    p.threads = current.threads;
    return p;
}

void FullDataSettingsGroup::setExpanded(bool on) {
    const QSignalBlocker b(header_);
    header_->setChecked(on);
    header_->setArrowType(on ? Qt::DownArrow : Qt::RightArrow);
    body_->setVisible(on);
}

bool FullDataSettingsGroup::isExpanded() const { return header_->isChecked(); }

void FullDataSettingsGroup::setSettings(const RenderSettings& s) {
    form_->setSettings(s);
    setVisible(modeInfo(s.mode).reads("full_data"));
}

FullDataParams FullDataSettingsGroup::state(FullDataParams base) const {
    RenderSettings s;
    s.fullData = base;
    return form_->state(s).fullData;
}

QComboBox* FullDataSettingsGroup::backendBox() const { return form_->control<QComboBox>("full_data.backend"); }
QSpinBox* FullDataSettingsGroup::kBox() const { return form_->control<QSpinBox>("full_data.k"); }
QSpinBox* FullDataSettingsGroup::mBox() const { return form_->control<QSpinBox>("full_data.M"); }
QSpinBox* FullDataSettingsGroup::efConstructionBox() const {
    return form_->control<QSpinBox>("full_data.ef_construction");
}
QSpinBox* FullDataSettingsGroup::efBox() const { return form_->control<QSpinBox>("full_data.ef"); }
QSpinBox* FullDataSettingsGroup::exactMaxPointsBox() const {
    return form_->control<QSpinBox>("full_data.exact_max_points");
}
QSpinBox* FullDataSettingsGroup::nlistBox() const { return form_->control<QSpinBox>("full_data.nlist"); }
QSpinBox* FullDataSettingsGroup::nprobeBox() const { return form_->control<QSpinBox>("full_data.nprobe"); }
QSpinBox* FullDataSettingsGroup::flannTreesBox() const { return form_->control<QSpinBox>("full_data.flann_trees"); }
QSpinBox* FullDataSettingsGroup::flannChecksBox() const { return form_->control<QSpinBox>("full_data.flann_checks"); }
QComboBox* FullDataSettingsGroup::aggregationBox() const { return form_->control<QComboBox>("full_data.aggregation"); }
QCheckBox* FullDataSettingsGroup::mstFilterBox() const { return form_->control<QCheckBox>("full_data.mst_filter"); }
QDoubleSpinBox* FullDataSettingsGroup::mstSlackBox() const {
    return form_->control<QDoubleSpinBox>("full_data.mst_slack");
}
QDoubleSpinBox* FullDataSettingsGroup::retireFactorBox() const {
    return form_->control<QDoubleSpinBox>("full_data.retire_factor");
}
QDoubleSpinBox* FullDataSettingsGroup::refineSpreadBox() const {
    return form_->control<QDoubleSpinBox>("full_data.refine_spread");
}
QSpinBox* FullDataSettingsGroup::refineEfBox() const { return form_->control<QSpinBox>("full_data.refine_ef"); }
QCheckBox* FullDataSettingsGroup::skipMaskedBox() const { return form_->control<QCheckBox>("full_data.skip_masked"); }
QCheckBox* FullDataSettingsGroup::waveErtBox() const { return form_->control<QCheckBox>("full_data.wave_ert"); }
QCheckBox* FullDataSettingsGroup::skipTightCellsBox() const {
    return form_->control<QCheckBox>("full_data.skip_tight_cells");
}
QDoubleSpinBox* FullDataSettingsGroup::tightDataEpsBox() const {
    return form_->control<QDoubleSpinBox>("full_data.tight_cell_data_eps");
}
QDoubleSpinBox* FullDataSettingsGroup::tightEmbeddingEpsBox() const {
    return form_->control<QDoubleSpinBox>("full_data.tight_cell_embedding_eps");
}
QCheckBox* FullDataSettingsGroup::seedFromCornerBox() const {
    return form_->control<QCheckBox>("full_data.seed_from_corner");
}
QCheckBox* FullDataSettingsGroup::mixtureSearchBox() const {
    return form_->control<QCheckBox>("full_data.mixture_search");
}
QCheckBox* FullDataSettingsGroup::librarySearchBox() const {
    return form_->control<QCheckBox>("full_data.library_search");
}
QComboBox* FullDataSettingsGroup::fieldFactorBox() const { return form_->control<QComboBox>("full_data.field_factor"); }
QSpinBox* FullDataSettingsGroup::memoryBudgetBox() const {
    return form_->control<QSpinBox>("full_data.memory_budget_mb");
}
QSpinBox* FullDataSettingsGroup::threadsBox() const { return form_->control<QSpinBox>("full_data.threads"); }
QLineEdit* FullDataSettingsGroup::indexCacheEdit() const { return form_->control<QLineEdit>("full_data.index_cache"); }

} // namespace mvr::ui
