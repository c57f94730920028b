#pragma once
// The transfer-function editor (docs/decisions.md K2, K3): the embedding canvas with its tool bar (rectangle /
// lasso, density / points, colour map, undo / redo), the hover read-out (raw embedding
// coordinates and the voxels the region under the cursor covers), the region list (rename, hide,
// solo, reorder, voxel counts; RegionListWidget.h), and the selected region's
// colour (with alpha), alpha gradient (with a live preview) and the global alpha. No GL.
#include "core/AlphaGradient.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;
class QToolButton;

namespace mvr::ui {

class ColorPicker;
class RegionListWidget;
class SceneDocument;
class TfCanvas;

class TfEditorWidget : public QWidget {
    Q_OBJECT
public:
    enum GradientField { XOffset, YOffset, Width, Height };

    explicit TfEditorWidget(SceneDocument* doc, QWidget* parent = nullptr);

    TfCanvas* canvas() const { return canvas_; }
    ColorPicker* colorPicker() const { return picker_; }
    QCheckBox* gradientEnabled() const { return gradEnabled_; }
    QComboBox* gradientType() const { return gradType_; }
    QDoubleSpinBox* gradientSpin(GradientField f) const { return gradSpins_[f]; }
    QSpinBox* gradientRotation() const { return gradRotation_; }
    QLabel* gradientPreview() const { return gradPreview_; }
    QCheckBox* globalAlphaEnabled() const { return globalEnabled_; }
    QSpinBox* globalAlphaValue() const { return globalValue_; }
    QLabel* hoverLabel() const { return hoverLabel_; }
    QToolButton* rectangleTool() const { return rectTool_; }
    QToolButton* lassoTool() const { return lassoTool_; }
    QComboBox* displayBox() const { return displayBox_; }
    QCheckBox* showMaskedBox() const { return maskedBox_; }
    RegionListWidget* regionList() const { return regionList_; }
    QLabel* regionLabel() const { return regionLabel_; }
    // What the read-out shows when the cursor is over no point of the plot.
    static QString hoverHint();

protected:
    void resizeEvent(QResizeEvent* e) override;

private:
    void refreshSelection();  // the controls show the selected region
    void refreshGlobalAlpha();
    void refreshPreview();
    void editGradient(int mergeKey);
    void editGlobalAlpha(int mergeKey);

    SceneDocument* doc_;
    TfCanvas* canvas_ = nullptr;
    QToolButton* rectTool_ = nullptr;
    QToolButton* lassoTool_ = nullptr;
    QComboBox* displayBox_ = nullptr;
    QCheckBox* maskedBox_ = nullptr;
    QComboBox* colorMapBox_ = nullptr;
    QLabel* hoverLabel_ = nullptr;
    RegionListWidget* regionList_ = nullptr;
    QGroupBox* regionBox_ = nullptr;
    QLabel* regionLabel_ = nullptr;
    ColorPicker* picker_ = nullptr;
    QPushButton* deleteButton_ = nullptr;
    QGroupBox* gradientBox_ = nullptr;
    QCheckBox* gradEnabled_ = nullptr;
    QComboBox* gradType_ = nullptr;
    QDoubleSpinBox* gradSpins_[4] = {};
    QSpinBox* gradRotation_ = nullptr;
    QLabel* gradPreview_ = nullptr;
    QCheckBox* globalEnabled_ = nullptr;
    QSlider* globalSlider_ = nullptr;
    QSpinBox* globalValue_ = nullptr;
    bool updating_ = false;
};

} // namespace mvr::ui
