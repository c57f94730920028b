#include "SettingsActions.h"

#include "core/Error.h"
#include "ui/SceneDocument.h"

#include <actions/ColorAction.h>
#include <actions/DecimalAction.h>
#include <actions/IntegralAction.h>
#include <actions/OptionAction.h>
#include <actions/ToggleAction.h>

#include <QColor>

#include <algorithm>
#include <climits>
#include <cmath>

namespace mvr::mvplugin {

using namespace mv::gui;

namespace {


QString qs(std::string_view v) { return QString::fromUtf8(v.data(), qsizetype(v.size())); }

double rounded(double v) { return std::round(v * 1e4) / 1e4; }

int clampInt(double v) { return int(std::clamp(v, double(INT_MIN), double(INT_MAX))); }

QColor toColor(const glm::dvec4& c) { return QColor::fromRgbF(float(c.r), float(c.g), float(c.b), float(c.a)); }

} // namespace

SettingsActions::SettingsActions(QObject* parent, ui::SceneDocument* doc)
    : QObject(parent), doc_(doc), error_(this, "Settings error") {
    error_.setEnabled(false);
    error_.setToolTip("Why the last settings change was refused (mvr's message)");
    for (std::string_view g : settingGroups()) {
        auto* group = new GroupAction(this, qs(g), true);
        group->setShowLabels(true);
        groups_.push_back(group);
        for (const SettingSpec& s : settingsSchema())
            if (s.group == g) build(s, group);
    }
    if (!groups_.empty()) groups_.front()->addAction(&error_);
    error_.setVisible(false);
    connect(doc_, &ui::SceneDocument::settingsChanged, this, &SettingsActions::refresh);
    connect(doc_, &ui::SceneDocument::dataChanged, this, &SettingsActions::refresh);
    refresh();
}

bool SettingsActions::acts(const SettingSpec& spec, const RenderSettings& settings, int dims) {
    if (spec.belowDims && dims <= 0) return false;
    return spec.acts(settings); // the mode reads it and it acts given the other settings
}

void SettingsActions::build(const SettingSpec& spec, GroupAction* group) {
    Binding b;
    b.spec = &spec;
    const QString label = qs(spec.label);
    const QString tip = qs(spec.tooltip) + " (" + QString::fromStdString(spec.rangeText()) + ")";
    const SettingSpec* sp = &spec;
    switch (spec.type) {
    case SettingType::Bool: {
        auto* a = new ToggleAction(this, label);
        connect(a, &ToggleAction::toggled, this, [this, sp](bool on) {
            if (!updating_) write(*sp, on);
        });
        b.actions.push_back(a);
        b.show = [a](const SettingValue& v) { a->setChecked(std::get<bool>(v)); };
        break;
    }
    case SettingType::Int: {
        const int lo = spec.zeroMeansOff ? 0 : clampInt(spec.min);
        auto* a = new IntegralAction(this, label, lo, clampInt(spec.max), lo);
        connect(a, &IntegralAction::valueChanged, this, [this, sp](std::int32_t v) {
            if (!updating_) write(*sp, int(v));
        });
        b.actions.push_back(a);
        b.show = [this, a, sp](const SettingValue& v) {
            if (sp->belowDims) {
                const int d = doc_->scene().volume ? doc_->scene().volume->dims() : 0;
                a->setMaximum(std::max(0, d - 1));
            }
            a->setValue(std::get<int>(v));
        };
        break;
    }
    case SettingType::Double: {
        auto* a = new DecimalAction(this, label, float(spec.min), float(spec.max), float(spec.min), spec.decimals);
        a->setSingleStep(float(spec.uiStep > 0 ? spec.uiStep : 0.01));
        if (!spec.unit.empty()) a->setSuffix(" " + qs(spec.unit));
        connect(a, &DecimalAction::valueChanged, this, [this, sp](float v) {
            if (!updating_) write(*sp, rounded(v));
        });
        b.actions.push_back(a);
        b.show = [a](const SettingValue& v) { a->setValue(float(std::get<double>(v))); };
        break;
    }
    case SettingType::Choice: {
        QStringList options;
        for (const std::string& c : spec.choices()) options << QString::fromStdString(c);
        auto* a = new OptionAction(this, label, options, options.value(0));
        connect(a, &OptionAction::currentTextChanged, this, [this, sp](const QString& t) {
            if (!updating_ && !t.isEmpty()) write(*sp, t.toStdString());
        });
        b.actions.push_back(a);
        b.show = [a](const SettingValue& v) { a->setCurrentText(QString::fromStdString(std::get<std::string>(v))); };
        break;
    }
    case SettingType::Rgba: {
        auto* a = new ColorAction(this, label);
        connect(a, &ColorAction::colorChanged, this, [this, sp](const QColor& c) {
            if (!updating_) write(*sp, glm::dvec4(c.redF(), c.greenF(), c.blueF(), c.alphaF()));
        });
        b.actions.push_back(a);
        b.show = [a](const SettingValue& v) { a->setColor(toColor(std::get<glm::dvec4>(v))); };
        break;
    }
    case SettingType::Vec3: {
        std::vector<DecimalAction*> xyz;
        const char* axes[3] = {"X", "Y", "Z"};
        for (int k = 0; k < 3; ++k) {
            auto* a = new DecimalAction(this, label + " " + axes[k], float(spec.min), float(spec.max), float(spec.min),
                                        spec.decimals);
            a->setSingleStep(float(spec.uiStep > 0 ? spec.uiStep : 0.01));
            connect(a, &DecimalAction::valueChanged, this, [this, sp, k](float v) {
                if (updating_) return;
                glm::dvec3 cur = std::get<glm::dvec3>(sp->get(doc_->scene().settings));
                cur[k] = rounded(v);
                write(*sp, cur);
            });
            xyz.push_back(a);
            b.actions.push_back(a);
        }
        b.show = [xyz](const SettingValue& v) {
            const glm::dvec3 c = std::get<glm::dvec3>(v);
            for (int k = 0; k < 3; ++k) xyz[std::size_t(k)]->setValue(float(c[k]));
        };
        break;
    }
    case SettingType::Path: {
        auto* a = new StringAction(this, label);
        connect(a, &StringAction::stringChanged, this, [this, sp](const QString& t) {
            if (!updating_) write(*sp, t.toStdString());
        });
        b.actions.push_back(a);
        b.show = [a](const SettingValue& v) { a->setString(QString::fromStdString(std::get<std::string>(v))); };
        break;
    }
    }
    for (WidgetAction* a : b.actions) {
        a->setToolTip(tip);
        // Names in projects and for tests: the schema key (plus the axis of a Vec3).
        a->setObjectName(qs(spec.key));
        group->addAction(a);
    }
    bindings_.push_back(std::move(b));
}

void SettingsActions::write(const SettingSpec& spec, const SettingValue& v) {
    RenderSettings s = doc_->scene().settings;
    spec.set(s, v);
    try {
        doc_->setSettings(s);
        error_.setString({});
        error_.setVisible(false);
    } catch (const std::exception& e) { // InputError: the combination is invalid; the scene is unchanged
        error_.setString(QString::fromUtf8(e.what()));
        error_.setVisible(true);
        refresh(); // the actions go back to what the scene holds
    }
}

void SettingsActions::refresh() {
    const RenderSettings& s = doc_->scene().settings;
    const int dims = doc_->scene().volume ? doc_->scene().volume->dims() : 0;
    ++updating_;
    for (const Binding& b : bindings_) {
        b.show(b.spec->get(s));
        const bool on = acts(*b.spec, s, dims);
        for (WidgetAction* a : b.actions) a->setEnabled(on);
    }
    --updating_;
}

std::vector<WidgetAction*> SettingsActions::actions(const QString& key) const {
    for (const Binding& b : bindings_)
        if (qs(b.spec->key) == key) return b.actions;
    return {};
}

QString SettingsActions::error() const { return error_.getString(); }

QString SettingsActions::setFromText(const QString& key, const QString& text) {
    const SettingSpec* spec = findSetting(key.toStdString());
    const std::vector<WidgetAction*> as = actions(key);
    if (!spec || as.empty()) return "no setting " + key;
    std::string why;
    const std::optional<SettingValue> v = parseSettingValue(*spec, text.toStdString(), &why);
    if (!v) return QString::fromStdString(why);
    // Through the actions, as a user's edit arrives.
    switch (spec->type) {
    case SettingType::Bool: static_cast<ToggleAction*>(as[0])->setChecked(std::get<bool>(*v)); break;
    case SettingType::Int: static_cast<IntegralAction*>(as[0])->setValue(std::get<int>(*v)); break;
    case SettingType::Double: static_cast<DecimalAction*>(as[0])->setValue(float(std::get<double>(*v))); break;
    case SettingType::Choice:
        static_cast<OptionAction*>(as[0])->setCurrentText(QString::fromStdString(std::get<std::string>(*v)));
        break;
    case SettingType::Rgba: static_cast<ColorAction*>(as[0])->setColor(toColor(std::get<glm::dvec4>(*v))); break;
    case SettingType::Vec3:
        for (int k = 0; k < 3; ++k)
            static_cast<DecimalAction*>(as[std::size_t(k)])->setValue(float(std::get<glm::dvec3>(*v)[k]));
        break;
    case SettingType::Path:
        static_cast<StringAction*>(as[0])->setString(QString::fromStdString(std::get<std::string>(*v)));
        break;
    }
    return error();
}

} // namespace mvr::mvplugin
