#pragma once
// A compact colour picker with alpha (docs/decisions.md K3): a swatch that opens a QColorDialog with an
// alpha channel (live: every change in the dialog is an edit), and integer sliders Hue 0–359,
// Saturation 0–255, Lightness 0–255 (HSL) and Alpha 0–255. Used for TF regions and matrix cells.
#include <QColor>
#include <QWidget>

class QColorDialog;
class QSlider;
class QSpinBox;
class QToolButton;

namespace mvr::ui {

class ColorPicker : public QWidget {
    Q_OBJECT
public:
    enum Channel { Hue, Saturation, Lightness, Alpha };

    explicit ColorPicker(QWidget* parent = nullptr);

    QColor color() const { return color_; }
    // Shows `c` without emitting colorEdited.
    void setColor(const QColor& c);

    QSlider* slider(Channel ch) const { return sliders_[ch]; }
    QSpinBox* spinBox(Channel ch) const { return spins_[ch]; }
    QToolButton* swatch() const { return swatch_; }

signals:
    // The user changed the colour (slider, spin box or dialog).
    void colorEdited(const QColor& c);
    // A continuous change (slider drag, dialog session) ended: the host closes its undo step.
    void editFinished();

private:
    void showColor(const QColor& c);
    void fromControls();
    void updateSwatch();
    void openDialog();

    QColor color_{122, 122, 255, 50};
    QToolButton* swatch_ = nullptr;
    QSlider* sliders_[4] = {};
    QSpinBox* spins_[4] = {};
    QColorDialog* dialog_ = nullptr;
    QColor initialDialogColor_; // restored when the dialog is cancelled
    bool updating_ = false;
};

} // namespace mvr::ui
