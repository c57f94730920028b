#pragma once
// The render settings (docs/scene-format.md): mode (every row of the mode table), step size,
// clip box, early-ray-termination threshold, shading, clutter removal, MIP dimension (the
// volume's dimension names), empty-space skipping, background, and — shown in the full-data
// modes — the full-data pipeline's parameters (FullDataSettingsGroup). The panel holds no state
// of its own (docs/decisions.md D20): it is built from the scene's RenderSettings, every change is written to
// the scene at once, and it re-reads the scene whenever the settings change elsewhere.
#include "core/RenderSettings.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QToolButton;

namespace mvr::ui {

class FullDataSettingsGroup;
class SceneDocument;

class SettingsPanel : public QWidget {
    Q_OBJECT
public:
    explicit SettingsPanel(SceneDocument* doc, QWidget* parent = nullptr);

    // What the controls show, as settings (fields without a control are the scene's).
    RenderSettings panelState() const;
    // Decimals of the spin boxes: shown values are the scene's rounded to this many places.
    static constexpr int kDecimals = 4;

    QComboBox* modeBox() const { return mode_; }
    QDoubleSpinBox* stepBox() const { return step_; }
    QDoubleSpinBox* clipMinBox(int axis) const { return clipMin_[axis]; }
    QDoubleSpinBox* clipMaxBox(int axis) const { return clipMax_[axis]; }
    QDoubleSpinBox* ertBox() const { return ert_; }
    QCheckBox* shadingBox() const { return shading_; }
    QCheckBox* clutterBox() const { return clutter_; }
    QComboBox* mipDimensionBox() const { return mipDim_; }
    QCheckBox* emptySpaceBox() const { return ess_; }
    QToolButton* backgroundButton() const { return background_; }
    QLabel* errorLabel() const { return error_; }
    FullDataSettingsGroup* fullDataGroup() const { return fullData_; }

private:
    void refresh(); // controls ← scene
    void write(RenderSettings s); // scene ← one edited field
    void refreshDataset();

    SceneDocument* doc_;
    QLabel* dataset_ = nullptr;
    QComboBox* mode_ = nullptr;
    QDoubleSpinBox* step_ = nullptr;
    QDoubleSpinBox* clipMin_[3] = {};
    QDoubleSpinBox* clipMax_[3] = {};
    QDoubleSpinBox* ert_ = nullptr;
    QCheckBox* shading_ = nullptr;
    QCheckBox* clutter_ = nullptr;
    QComboBox* mipDim_ = nullptr;
    QCheckBox* ess_ = nullptr;
    QToolButton* background_ = nullptr;
    FullDataSettingsGroup* fullData_ = nullptr;
    QLabel* error_ = nullptr;
    glm::dvec4 shownBackground_{0.0, 0.0, 0.0, 1.0};
    bool updating_ = false;
};

} // namespace mvr::ui
