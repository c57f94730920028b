#pragma once
// The render settings as ManiVault actions, generated from mvr's settings schema
// (core/SettingsSchema.h): one action per SettingSpec chosen by its type, grouped per
// SettingSpec::group in GroupActions. This file is the only place that maps the schema to actions.
// The actions hold no state of their own: a value change writes the scene's settings through
// SceneDocument::setSettings (an invalid combination leaves the scene as it was and shows mvr's
// error message in the error action), and every change of the scene's settings re-reads them.
// An action is enabled exactly where SettingSpec::acts says the setting acts (the mode reads it and
// the other settings let it act: M only for the graph backends, …), like mvr-studio's panel.
#include "core/SettingsSchema.h"

#include <actions/GroupAction.h>
#include <actions/StringAction.h>
#include <actions/WidgetAction.h>

#include <QObject>
#include <QString>

#include <functional>
#include <string>
#include <vector>

namespace mvr::ui {
class SceneDocument;
}

namespace mvr::mvplugin {

class SettingsActions : public QObject {
    Q_OBJECT
public:
    SettingsActions(QObject* parent, ui::SceneDocument* doc);

    // One group per schema group, in schema order.
    const std::vector<mv::gui::GroupAction*>& groups() const { return groups_; }
    // The actions of one setting (three for a Vec3, one otherwise); empty for an unknown key.
    std::vector<mv::gui::WidgetAction*> actions(const QString& key) const;
    // Sets one setting through its action(s) as a user would, from mvr's text form of the value
    // ("0.25", "true", "[0, 0.5, 0]", "mip"); returns the error shown afterwards (empty = accepted).
    QString setFromText(const QString& key, const QString& text);
    // The last rejected change's message (mvr's InputError text); empty when the last was accepted.
    QString error() const;
    mv::gui::StringAction& errorAction() { return error_; }

    // Whether the control of `spec` acts under `settings` (SettingSpec::acts; mip_dimension also
    // needs a volume with dimensions).
    static bool acts(const SettingSpec& spec, const RenderSettings& settings, int dims);

private:
    struct Binding {
        const SettingSpec* spec = nullptr;
        std::vector<mv::gui::WidgetAction*> actions;
        std::function<void(const SettingValue&)> show; // action(s) ← value, silently
    };
    void refresh(); // actions ← scene
    void write(const SettingSpec& spec, const SettingValue& v);
    void build(const SettingSpec& spec, mv::gui::GroupAction* group);

    ui::SceneDocument* doc_;
    std::vector<mv::gui::GroupAction*> groups_;
    std::vector<Binding> bindings_;
    mv::gui::StringAction error_;
    int updating_ = 0;
};

} // namespace mvr::mvplugin
