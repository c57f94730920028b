#include "ui/SettingsForm.h"

#include "core/RenderMode.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPainter>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QToolButton>

#include <algorithm>
#include <cmath>

namespace mvr::ui {

namespace {

QString qs(std::string_view v) { return QString::fromUtf8(v.data(), qsizetype(v.size())); }

// An int with this few valid values is a menu (e.g. "off, 2, 3, 4").
bool isSmallMenu(const SettingSpec& s) { return s.type == SettingType::Int && s.zeroMeansOff && s.max - s.min <= 8; }

void compact(QAbstractSpinBox* s) {
    // The size hint follows the widest value of the range (up to 2^24 or 10^6): the form would be
    // wider than its dock. The field still grows with the panel.
    s->setMinimumWidth(s->fontMetrics().horizontalAdvance(QStringLiteral("0000.0000")) + 32);
    s->setKeyboardTracking(false); // one edit per committed value, not per keystroke
}

QDoubleSpinBox* doubleSpin(const SettingSpec& s, QWidget* parent) {
    auto* d = new QDoubleSpinBox(parent);
    d->setDecimals(s.decimals);
    d->setRange(s.min, s.max);
    d->setSingleStep(s.uiStep > 0 ? s.uiStep : 0.01);
    if (!s.unit.empty()) d->setSuffix(QStringLiteral(" ") + qs(s.unit));
    if (!s.zeroText.empty() && s.min == 0.0) d->setSpecialValueText(qs(s.zeroText));
    compact(d);
    return d;
}

QIcon swatch(const glm::dvec4& c) {
    QPixmap pm(28, 16);
    pm.fill(QColor::fromRgbF(float(c.r), float(c.g), float(c.b), float(c.a)));
    QPainter p(&pm);
    p.setPen(QColor(60, 60, 60));
    p.drawRect(0, 0, pm.width() - 1, pm.height() - 1);
    return QIcon(pm);
}

QString tooltipOf(const SettingSpec& s) {
    return qs(s.tooltip) + QStringLiteral("\n") + QObject::tr("Key %1, %2").arg(qs(s.key), qs(s.rangeText()));
}

} // namespace

SettingsForm::SettingsForm(const std::vector<std::string_view>& groups, QWidget* parent) : QWidget(parent) {
    form_ = new QFormLayout(this);
    form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form_->setVerticalSpacing(4);
    form_->setContentsMargins(0, 0, 0, 0);
    for (const SettingSpec& spec : settingsSchema()) {
        if (std::find(groups.begin(), groups.end(), spec.group) == groups.end()) continue;
        Row row;
        row.spec = &spec;
        row.control = makeControl(spec, row);
        row.control->setToolTip(tooltipOf(spec));
        if (spec.type == SettingType::Bool)
            form_->addRow(row.control); // the check box carries the label
        else
            form_->addRow(qs(spec.label), row.control);
        rows_.push_back(std::move(row));
    }
}

QWidget* SettingsForm::makeControl(const SettingSpec& spec, Row& row) {
    switch (spec.type) {
    case SettingType::Bool: {
        auto* c = new QCheckBox(qs(spec.label), this);
        connect(c, &QCheckBox::toggled, this, [this, &spec](bool on) { emitEdit(spec, on); });
        return c;
    }
    case SettingType::Int: {
        if (isSmallMenu(spec) || spec.belowDims) {
            auto* box = new QComboBox(this);
            if (isSmallMenu(spec)) {
                box->addItem(qs(spec.zeroText.empty() ? std::string_view("0") : spec.zeroText), 0);
                for (int v = int(spec.min); v <= int(spec.max); ++v) box->addItem(QString::number(v), v);
            } else {
                box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
                box->setMinimumContentsLength(10);
            }
            connect(box, &QComboBox::currentIndexChanged, this, [this, &spec, box](int i) {
                if (i >= 0) emitEdit(spec, box->itemData(i).toInt());
            });
            return box;
        }
        auto* s = new QSpinBox(this);
        s->setRange(spec.zeroMeansOff ? 0 : int(spec.min), int(spec.max));
        if (!spec.unit.empty()) s->setSuffix(QStringLiteral(" ") + qs(spec.unit));
        if (!spec.zeroText.empty() && s->minimum() == 0) s->setSpecialValueText(qs(spec.zeroText));
        compact(s);
        connect(s, &QSpinBox::valueChanged, this, [this, &spec](int v) { emitEdit(spec, v); });
        return s;
    }
    case SettingType::Double: {
        QDoubleSpinBox* d = doubleSpin(spec, this);
        connect(d, &QDoubleSpinBox::valueChanged, this, [this, &spec](double v) { emitEdit(spec, v); });
        return d;
    }
    case SettingType::Choice: {
        auto* box = new QComboBox(this);
        for (const std::string& c : spec.choices()) {
            QString text = qs(c);
            QString tip;
            if (spec.key == "mode") { // the mode table's labels and help
                const ModeInfo& m = modeInfo(*parseRenderMode(c));
                text += QStringLiteral(" — ") + qs(m.label);
                tip = qs(m.help);
            }
            box->addItem(text, qs(c));
            if (!tip.isEmpty()) box->setItemData(box->count() - 1, tip, Qt::ToolTipRole);
        }
        // The long labels show in the pop-up; the box itself stays narrow enough for a dock.
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        box->setMinimumContentsLength(16);
        connect(box, &QComboBox::currentIndexChanged, this, [this, &spec, box](int i) {
            if (i >= 0) emitEdit(spec, box->itemData(i).toString().toStdString());
        });
        return box;
    }
    case SettingType::Vec3: {
        auto* holder = new QWidget(this);
        auto* lay = new QHBoxLayout(holder);
        lay->setContentsMargins(0, 0, 0, 0);
        for (int a = 0; a < 3; ++a) {
            QDoubleSpinBox* d = doubleSpin(spec, holder);
            d->setMinimumWidth(0);
            lay->addWidget(d);
            row.components.push_back(d);
        }
        for (QDoubleSpinBox* d : row.components)
            connect(d, &QDoubleSpinBox::valueChanged, this, [this, &spec, xyz = row.components](double) {
                emitEdit(spec, glm::dvec3(xyz[0]->value(), xyz[1]->value(), xyz[2]->value()));
            });
        return holder;
    }
    case SettingType::Rgba: {
        auto* b = new QToolButton(this);
        b->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
        b->setIconSize(QSize(28, 16));
        connect(b, &QToolButton::clicked, this, [this, &spec] {
            const glm::dvec4 c = colors_[std::string(spec.key)];
            const QColor picked = QColorDialog::getColor(
                QColor::fromRgbF(float(c.r), float(c.g), float(c.b), float(c.a)), this, qs(spec.label),
                QColorDialog::ShowAlphaChannel | QColorDialog::DontUseNativeDialog);
            if (!picked.isValid()) return;
            emitEdit(spec, glm::dvec4(picked.redF(), picked.greenF(), picked.blueF(), picked.alphaF()));
        });
        return b;
    }
    case SettingType::Path: {
        auto* e = new QLineEdit(this);
        if (!spec.zeroText.empty()) e->setPlaceholderText(qs(spec.zeroText));
        connect(e, &QLineEdit::editingFinished, this, [this, &spec, e] {
            // Also sent when the field merely loses focus: only a typed change is an edit.
            if (!e->isModified()) return;
            e->setModified(false);
            emitEdit(spec, e->text().toStdString());
        });
        return e;
    }
    }
    return new QWidget(this);
}

void SettingsForm::emitEdit(const SettingSpec& spec, const SettingValue& v) {
    if (updating_) return;
    const SettingSpec* s = &spec;
    emit edited(qs(spec.key), [s, v](RenderSettings& r) { s->set(r, v); });
}

SettingValue SettingsForm::shown(const Row& row) const {
    const SettingSpec& s = *row.spec;
    switch (s.type) {
    case SettingType::Bool: return static_cast<QCheckBox*>(row.control)->isChecked();
    case SettingType::Int:
        if (auto* box = qobject_cast<QComboBox*>(row.control)) return box->currentData().toInt();
        return static_cast<QSpinBox*>(row.control)->value();
    case SettingType::Double: return static_cast<QDoubleSpinBox*>(row.control)->value();
    case SettingType::Choice: return static_cast<QComboBox*>(row.control)->currentData().toString().toStdString();
    case SettingType::Vec3:
        return glm::dvec3(row.components[0]->value(), row.components[1]->value(), row.components[2]->value());
    case SettingType::Rgba: return colors_.at(std::string(s.key));
    case SettingType::Path: return static_cast<QLineEdit*>(row.control)->text().toStdString();
    }
    return false;
}

void SettingsForm::show(const Row& row, const SettingValue& v) {
    const SettingSpec& s = *row.spec;
    switch (s.type) {
    case SettingType::Bool: static_cast<QCheckBox*>(row.control)->setChecked(std::get<bool>(v)); break;
    case SettingType::Int:
        if (auto* box = qobject_cast<QComboBox*>(row.control)) {
            const int i = box->findData(std::get<int>(v));
            if (i >= 0) box->setCurrentIndex(i);
        } else {
            static_cast<QSpinBox*>(row.control)->setValue(std::get<int>(v));
        }
        break;
    case SettingType::Double: static_cast<QDoubleSpinBox*>(row.control)->setValue(std::get<double>(v)); break;
    case SettingType::Choice: {
        auto* box = static_cast<QComboBox*>(row.control);
        box->setCurrentIndex(box->findData(qs(std::get<std::string>(v))));
        break;
    }
    case SettingType::Vec3:
        for (int a = 0; a < 3; ++a) row.components[std::size_t(a)]->setValue(std::get<glm::dvec3>(v)[a]);
        break;
    case SettingType::Rgba: {
        const glm::dvec4 c = std::get<glm::dvec4>(v);
        colors_[std::string(s.key)] = c;
        auto* b = static_cast<QToolButton*>(row.control);
        b->setIcon(swatch(c));
        b->setText(QColor::fromRgbF(float(c.r), float(c.g), float(c.b), float(c.a)).name(QColor::HexArgb));
        break;
    }
    case SettingType::Path: static_cast<QLineEdit*>(row.control)->setText(QString::fromStdString(std::get<std::string>(v))); break;
    }
}

void SettingsForm::setSettings(const RenderSettings& s) {
    updating_ = true;
    for (const Row& row : rows_) {
        show(row, row.spec->get(s));
        bool on = row.spec->acts(s);
        if (row.spec->belowDims) on = on && static_cast<QComboBox*>(row.control)->count() > 0;
        row.control->setEnabled(on);
    }
    updating_ = false;
}

RenderSettings SettingsForm::state(RenderSettings base) const {
    for (const Row& row : rows_) {
        if (row.spec->belowDims && static_cast<QComboBox*>(row.control)->count() == 0) continue;
        row.spec->set(base, shown(row));
    }
    return base;
}

void SettingsForm::setDimensionNames(const std::vector<std::string>& names) {
    updating_ = true;
    for (const Row& row : rows_) {
        if (!row.spec->belowDims) continue;
        auto* box = static_cast<QComboBox*>(row.control);
        const QSignalBlocker b(box);
        box->clear();
        for (std::size_t k = 0; k < names.size(); ++k)
            box->addItem(QStringLiteral("%1: %2").arg(k).arg(QString::fromStdString(names[k])), int(k));
    }
    updating_ = false;
}

QWidget* SettingsForm::control(std::string_view key) const {
    for (const Row& row : rows_)
        if (row.spec->key == key) return row.control;
    return nullptr;
}

QDoubleSpinBox* SettingsForm::component(std::string_view key, int axis) const {
    for (const Row& row : rows_)
        if (row.spec->key == key && axis >= 0 && axis < int(row.components.size()))
            return row.components[std::size_t(axis)];
    return nullptr;
}

} // namespace mvr::ui
