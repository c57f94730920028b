#include "ui/SettingsPanel.h"

#include "core/Error.h"
#include "core/SettingsSchema.h"
#include "ui/FullDataSettingsGroup.h"
#include "ui/QtConvert.h"
#include "ui/SceneDocument.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QSignalBlocker>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>

namespace mvr::ui {

namespace {

QString fromView(std::string_view v) { return QString::fromUtf8(v.data(), qsizetype(v.size())); }

QString modeLabel(const ModeInfo& m) { return fromView(m.name) + QStringLiteral(" — ") + fromView(m.label); }

QDoubleSpinBox* spin(QWidget* parent, double lo, double hi, double step) {
    auto* s = new QDoubleSpinBox(parent);
    s->setDecimals(SettingsPanel::kDecimals);
    s->setRange(lo, hi);
    s->setSingleStep(step);
    s->setKeyboardTracking(false); // one edit per committed value, not per keystroke
    return s;
}

QIcon swatch(const QColor& c) {
    QPixmap pm(28, 16);
    pm.fill(c);
    QPainter p(&pm);
    p.setPen(QColor(60, 60, 60));
    p.drawRect(0, 0, pm.width() - 1, pm.height() - 1);
    return QIcon(pm);
}

} // namespace

SettingsPanel::SettingsPanel(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(4, 4, 4, 4);
    auto* form = new QFormLayout;
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form->setVerticalSpacing(4);
    dataset_ = new QLabel(this);
    dataset_->setWordWrap(true);
    form->addRow(tr("Dataset"), dataset_);

    mode_ = new QComboBox(this);
    for (const ModeInfo& m : modeTable()) {
        mode_->addItem(modeLabel(m), int(m.mode));
        mode_->setItemData(mode_->count() - 1, fromView(m.help), Qt::ToolTipRole);
    }
    // The long labels show in the pop-up; the box itself stays narrow enough for a dock.
    mode_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    mode_->setMinimumContentsLength(16);
    form->addRow(tr("Render mode"), mode_);
    const SettingSpec& stepSpec = *findSetting("step_size");
    step_ = spin(this, stepSpec.min, stepSpec.max, stepSpec.uiStep);
    step_->setSuffix(tr(" voxels"));
    form->addRow(tr("Step size"), step_);
    const char* axes[3] = {"X", "Y", "Z"};
    for (int a = 0; a < 3; ++a) {
        auto* row = new QHBoxLayout;
        clipMin_[a] = spin(this, 0.0, 1.0, 0.05);
        clipMax_[a] = spin(this, 0.0, 1.0, 0.05);
        row->addWidget(clipMin_[a]);
        row->addWidget(new QLabel(QStringLiteral("–"), this));
        row->addWidget(clipMax_[a]);
        form->addRow(tr("%1 clip range").arg(QLatin1String(axes[a])), row);
    }
    const SettingSpec& ertSpec = *findSetting("ert_threshold");
    ert_ = spin(this, ertSpec.min, ertSpec.max, ertSpec.uiStep);
    ert_->setToolTip(tr("Early ray termination at this accumulated opacity"));
    form->addRow(tr("ERT threshold"), ert_);
    shading_ = new QCheckBox(tr("Surface shading (material modes)"), this);
    form->addRow(QString(), shading_);
    clutter_ = new QCheckBox(tr("Clutter removal (material modes)"), this);
    form->addRow(QString(), clutter_);
    mipDim_ = new QComboBox(this);
    mipDim_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    mipDim_->setMinimumContentsLength(10);
    mipDim_->setToolTip(tr("The dimension the mip mode shows"));
    form->addRow(tr("MIP dimension"), mipDim_);
    ess_ = new QCheckBox(tr("Empty-space skipping"), this);
    form->addRow(QString(), ess_);
    background_ = new QToolButton(this);
    background_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    background_->setIconSize(QSize(28, 16));
    form->addRow(tr("Background"), background_);
    root->addLayout(form);
    fullData_ = new FullDataSettingsGroup(this);
    root->addWidget(fullData_);
    error_ = new QLabel(this);
    error_->setWordWrap(true);
    error_->setStyleSheet(QStringLiteral("color: #b00020"));
    error_->hide();
    root->addWidget(error_);
    root->addStretch(1);

    connect(mode_, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (updating_ || i < 0) return;
        RenderSettings s = doc_->scene().settings;
        s.mode = RenderMode(mode_->itemData(i).toInt());
        write(s);
    });
    connect(step_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (updating_) return;
        RenderSettings s = doc_->scene().settings;
        s.stepSize = v;
        write(s);
    });
    for (int a = 0; a < 3; ++a) {
        // Keep min ≤ max: moving one end past the other drags the other along.
        connect(clipMin_[a], &QDoubleSpinBox::valueChanged, this, [this, a](double v) {
            if (updating_) return;
            RenderSettings s = doc_->scene().settings;
            s.clipMin[a] = v;
            s.clipMax[a] = std::max(s.clipMax[a], v);
            write(s);
        });
        connect(clipMax_[a], &QDoubleSpinBox::valueChanged, this, [this, a](double v) {
            if (updating_) return;
            RenderSettings s = doc_->scene().settings;
            s.clipMax[a] = v;
            s.clipMin[a] = std::min(s.clipMin[a], v);
            write(s);
        });
    }
    connect(ert_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (updating_) return;
        RenderSettings s = doc_->scene().settings;
        s.ertThreshold = v;
        write(s);
    });
    auto toggle = [this](QCheckBox* box, bool RenderSettings::*field) {
        connect(box, &QCheckBox::toggled, this, [this, field](bool on) {
            if (updating_) return;
            RenderSettings s = doc_->scene().settings;
            s.*field = on;
            write(s);
        });
    };
    toggle(shading_, &RenderSettings::shading);
    toggle(clutter_, &RenderSettings::clutterRemoval);
    toggle(ess_, &RenderSettings::emptySpaceSkipping);
    connect(mipDim_, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (updating_ || i < 0) return;
        RenderSettings s = doc_->scene().settings;
        s.mipDimension = i;
        write(s);
    });
    connect(background_, &QToolButton::clicked, this, [this] {
        const glm::dvec4 b = doc_->scene().settings.background;
        const QColor c = QColorDialog::getColor(QColor::fromRgbF(float(b.r), float(b.g), float(b.b), float(b.a)), this,
                                                tr("Background"),
                                                QColorDialog::ShowAlphaChannel | QColorDialog::DontUseNativeDialog);
        if (!c.isValid()) return;
        RenderSettings s = doc_->scene().settings;
        s.background = glm::dvec4(c.redF(), c.greenF(), c.blueF(), c.alphaF());
        write(s);
    });

    connect(fullData_, &FullDataSettingsGroup::edited, this, [this](const FullDataSettingsGroup::Edit& apply) {
        if (updating_) return;
        RenderSettings s = doc_->scene().settings;
        apply(s.fullData);
        write(s);
    });

    connect(doc_, &SceneDocument::settingsChanged, this, &SettingsPanel::refresh);
    connect(doc_, &SceneDocument::dataChanged, this, &SettingsPanel::refreshDataset);
    refreshDataset();
    refresh();
}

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
    updating_ = true;
    const QSignalBlocker b(mipDim_);
    mipDim_->clear();
    if (sc.volume) {
        const Volume& v = *sc.volume;
        dataset_->setText(tr("%1 · %2×%3×%4 · D %5")
                              .arg(sc.name.empty() ? tr("(unnamed)") : qstr(sc.name))
                              .arg(v.width())
                              .arg(v.height())
                              .arg(v.depth())
                              .arg(v.dims()));
        for (int k = 0; k < v.dims(); ++k) mipDim_->addItem(QStringLiteral("%1: %2").arg(k).arg(qstr(v.dimensionName(k))));
    } else {
        dataset_->setText(tr("(no data loaded)"));
    }
    updating_ = false;
    refresh();
}

void SettingsPanel::refresh() {
    const RenderSettings& s = doc_->scene().settings;
    updating_ = true;
    mode_->setCurrentIndex(mode_->findData(int(s.mode)));
    step_->setValue(s.stepSize);
    for (int a = 0; a < 3; ++a) {
        clipMin_[a]->setValue(s.clipMin[a]);
        clipMax_[a]->setValue(s.clipMax[a]);
    }
    ert_->setValue(s.ertThreshold);
    shading_->setChecked(s.shading);
    clutter_->setChecked(s.clutterRemoval);
    ess_->setChecked(s.emptySpaceSkipping);
    if (s.mipDimension < mipDim_->count()) mipDim_->setCurrentIndex(s.mipDimension);
    // Each control is enabled where the mode table says the mode reads its setting.
    const ModeInfo& info = modeInfo(s.mode);
    shading_->setEnabled(info.reads("shading"));
    clutter_->setEnabled(info.reads("clutter_removal"));
    ess_->setEnabled(info.reads("empty_space_skipping"));
    mipDim_->setEnabled(info.reads("mip_dimension") && mipDim_->count() > 0);
    fullData_->setParams(s.fullData);
    fullData_->setVisible(info.reads("full_data"));
    shownBackground_ = s.background;
    const QColor bg = QColor::fromRgbF(float(s.background.r), float(s.background.g), float(s.background.b),
                                       float(s.background.a));
    background_->setIcon(swatch(bg));
    background_->setText(bg.name(QColor::HexArgb));
    updating_ = false;
}

RenderSettings SettingsPanel::panelState() const {
    RenderSettings s = doc_->scene().settings;
    s.mode = RenderMode(mode_->currentData().toInt());
    s.stepSize = step_->value();
    for (int a = 0; a < 3; ++a) {
        s.clipMin[a] = clipMin_[a]->value();
        s.clipMax[a] = clipMax_[a]->value();
    }
    s.ertThreshold = ert_->value();
    s.shading = shading_->isChecked();
    s.clutterRemoval = clutter_->isChecked();
    s.emptySpaceSkipping = ess_->isChecked();
    if (mipDim_->count() > 0) s.mipDimension = mipDim_->currentIndex();
    s.background = shownBackground_;
    s.fullData = fullData_->state(s.fullData);
    return s;
}

} // namespace mvr::ui
