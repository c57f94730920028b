#pragma once
// Form rows generated from the settings schema (core/SettingsSchema.h): one control per setting of
// the given groups, by type — a check box (bool), a spin box (int, number; the unit as suffix, the
// zeroText at 0), a combo box (choice; an int with few valid values; a dimension of the volume), a
// colour button (RGBA), three spin boxes (x, y, z), a line edit (path) — with the schema's label,
// tooltip and range. It holds no state: setSettings() shows settings (and enables each control
// exactly where SettingSpec::acts says the setting acts), a user edit emits edited() with the one
// change to apply, state() reads every control back. The settings panel and the full-data group
// are built from it; nothing here names a particular setting except the mode's menu labels.
#include "core/SettingsSchema.h"

#include <QWidget>

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

class QDoubleSpinBox;
class QFormLayout;

namespace mvr::ui {

class SettingsForm : public QWidget {
    Q_OBJECT
public:
    using Edit = std::function<void(RenderSettings&)>;

    // Rows for the settings of `groups`, in schema order.
    explicit SettingsForm(const std::vector<std::string_view>& groups, QWidget* parent = nullptr);

    void setSettings(const RenderSettings& s); // controls ← settings (emits nothing)
    // `base` with every setting that has a control replaced by what the control shows.
    RenderSettings state(RenderSettings base) const;
    // The choices of the settings that name a data dimension (SettingSpec::belowDims).
    void setDimensionNames(const std::vector<std::string>& names);

    // The control of `key` (nullptr when the form has none): QCheckBox, QSpinBox, QDoubleSpinBox,
    // QComboBox, QToolButton (colour), QLineEdit, or a QWidget holding three QDoubleSpinBoxes.
    QWidget* control(std::string_view key) const;
    template <class W> W* control(std::string_view key) const { return qobject_cast<W*>(control(key)); }
    // Component `axis` of a three-number setting.
    QDoubleSpinBox* component(std::string_view key, int axis) const;
    QFormLayout* form() const { return form_; }

signals:
    // `key` is the schema key of the edited setting.
    void edited(const QString& key, const mvr::ui::SettingsForm::Edit& apply);

private:
    struct Row {
        const SettingSpec* spec = nullptr;
        QWidget* control = nullptr;
        std::vector<QDoubleSpinBox*> components; // Vec3
    };
    QWidget* makeControl(const SettingSpec& spec, Row& row);
    void emitEdit(const SettingSpec& spec, const SettingValue& v);
    SettingValue shown(const Row& row) const;
    void show(const Row& row, const SettingValue& v);

    QFormLayout* form_ = nullptr;
    std::vector<Row> rows_;
    std::map<std::string, glm::dvec4, std::less<>> colors_; // what each colour button shows
    bool updating_ = false;
};

} // namespace mvr::ui
