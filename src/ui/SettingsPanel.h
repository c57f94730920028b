#pragma once
// The render settings: the dataset line, then the rows the settings schema generates (SettingsForm:
// mode, step size, ERT threshold, empty-space skipping, background, clip box, material options,
// MIP dimension — named after the volume's dimensions) and — shown in the modes that read them —
// the full-data pipeline's parameters (FullDataSettingsGroup). The panel holds no state of its
// own: it is built from the scene's RenderSettings, every change is written to the scene at once
// (a rejected one shows the error and the controls go back), and it re-reads the scene whenever the
// settings change elsewhere. Moving one end of the clip box past the other drags the other along.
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
class SettingsForm;

class SettingsPanel : public QWidget {
    Q_OBJECT
public:
    explicit SettingsPanel(SceneDocument* doc, QWidget* parent = nullptr);

    // What the controls show, as settings (fields without a control are the scene's).
    RenderSettings panelState() const;
    // Decimals of the spin boxes: shown values are the scene's rounded to this many places.
    static constexpr int kDecimals = 4;

    // The generated form of the settings outside the full-data group, and shortcuts into it.
    SettingsForm* form() const { return form_; }
    QComboBox* modeBox() const;
    QDoubleSpinBox* stepBox() const;
    QDoubleSpinBox* clipMinBox(int axis) const;
    QDoubleSpinBox* clipMaxBox(int axis) const;
    QDoubleSpinBox* ertBox() const;
    QCheckBox* shadingBox() const;
    QCheckBox* clutterBox() const;
    QComboBox* mipDimensionBox() const;
    QCheckBox* emptySpaceBox() const;
    QToolButton* backgroundButton() const;
    QLabel* errorLabel() const { return error_; }
    FullDataSettingsGroup* fullDataGroup() const { return fullData_; }

private:
    void refresh(); // controls ← scene
    void write(RenderSettings s); // scene ← one edited field
    void refreshDataset();

    SceneDocument* doc_;
    QLabel* dataset_ = nullptr;
    SettingsForm* form_ = nullptr;
    FullDataSettingsGroup* fullData_ = nullptr;
    QLabel* error_ = nullptr;
};

} // namespace mvr::ui
