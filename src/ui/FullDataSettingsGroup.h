#pragma once
// The full-data pipeline's parameters as a collapsible group of the settings panel: the presets
// "reference" and "default", then the rows the settings schema generates for its "Full-data
// search" group (SettingsForm; each enabled where it acts — M and ef only for the graph backends,
// the MST slack only with the filter, …). Like the panel it holds no state of its own:
// setSettings() shows the scene's settings, a user edit emits edited() with the one change to
// apply, and state() reads the controls back.
#include "core/RenderSettings.h"

#include <QWidget>

#include <functional>
#include <string_view>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QToolButton;

namespace mvr::ui {

class SettingsForm;

class FullDataSettingsGroup : public QWidget {
    Q_OBJECT
public:
    using Edit = std::function<void(RenderSettings&)>;
    static constexpr std::string_view kGroup = "Full-data search"; // the schema's group

    explicit FullDataSettingsGroup(QWidget* parent = nullptr);

    void setSettings(const RenderSettings& s); // controls ← settings (emits nothing)
    // `base` with every field that has a control replaced by what the control shows.
    FullDataParams state(FullDataParams base) const;
    // A preset applied to `current`: the algorithm's fields from the preset; the index cache
    // folder, memory budget and thread count (where and with what it runs) stay.
    static FullDataParams applyPreset(const FullDataParams& preset, const FullDataParams& current);

    void setExpanded(bool on);
    bool isExpanded() const;

    SettingsForm* form() const { return form_; }
    // Shortcuts into the form (tests, hosts).
    QComboBox* backendBox() const;
    QSpinBox* kBox() const;
    QSpinBox* mBox() const;
    QSpinBox* efConstructionBox() const;
    QSpinBox* efBox() const;
    QSpinBox* exactMaxPointsBox() const;
    QSpinBox* nlistBox() const;
    QSpinBox* nprobeBox() const;
    QSpinBox* flannTreesBox() const;
    QSpinBox* flannChecksBox() const;
    QComboBox* aggregationBox() const;
    QCheckBox* mstFilterBox() const;
    QDoubleSpinBox* mstSlackBox() const;
    QDoubleSpinBox* retireFactorBox() const;
    QDoubleSpinBox* refineSpreadBox() const;
    QSpinBox* refineEfBox() const;
    QCheckBox* skipMaskedBox() const;
    QCheckBox* waveErtBox() const;
    QCheckBox* skipTightCellsBox() const;
    QDoubleSpinBox* tightDataEpsBox() const;
    QDoubleSpinBox* tightEmbeddingEpsBox() const;
    QCheckBox* seedFromCornerBox() const;
    QCheckBox* mixtureSearchBox() const;
    QCheckBox* librarySearchBox() const;
    QComboBox* fieldFactorBox() const;
    QSpinBox* memoryBudgetBox() const;
    QSpinBox* threadsBox() const;
    QLineEdit* indexCacheEdit() const;
    QPushButton* referenceButton() const { return reference_; }
    QPushButton* defaultsButton() const { return defaults_; }

signals:
    void edited(const mvr::ui::FullDataSettingsGroup::Edit& apply);

private:
    QToolButton* header_ = nullptr;
    QWidget* body_ = nullptr;
    SettingsForm* form_ = nullptr;
    QPushButton *reference_ = nullptr, *defaults_ = nullptr;
};

} // namespace mvr::ui
