#include "ui/ColorPicker.h"

#include <QColorDialog>
#include <QGridLayout>
#include <QLabel>
#include <QPainter>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>

#include <algorithm>

namespace mvr::ui {

namespace {
QPixmap swatchPixmap(const QColor& c, QSize size) {
    QPixmap pm(size);
    QPainter p(&pm);
    const int cell = 6;
    for (int y = 0; y < size.height(); y += cell)
        for (int x = 0; x < size.width(); x += cell)
            p.fillRect(x, y, cell, cell, ((x + y) / cell) % 2 ? QColor(200, 200, 200) : QColor(255, 255, 255));
    p.fillRect(QRect(QPoint(0, 0), size), c);
    p.setPen(QColor(60, 60, 60));
    p.drawRect(0, 0, size.width() - 1, size.height() - 1);
    return pm;
}
} // namespace

ColorPicker::ColorPicker(QWidget* parent) : QWidget(parent) {
    auto* grid = new QGridLayout(this);
    grid->setContentsMargins(0, 0, 0, 0);
    grid->setHorizontalSpacing(6);
    grid->setVerticalSpacing(2);
    swatch_ = new QToolButton(this);
    swatch_->setToolTip(tr("Pick a colour (with alpha)…"));
    swatch_->setIconSize(QSize(40, 40));
    swatch_->setAutoRaise(true);
    grid->addWidget(swatch_, 0, 0, 4, 1);
    const char* names[4] = {QT_TR_NOOP("Hue"), QT_TR_NOOP("Sat"), QT_TR_NOOP("Light"), QT_TR_NOOP("Alpha")};
    const int maxima[4] = {359, 255, 255, 255};
    for (int ch = 0; ch < 4; ++ch) {
        auto* label = new QLabel(tr(names[ch]), this);
        sliders_[ch] = new QSlider(Qt::Horizontal, this);
        sliders_[ch]->setRange(0, maxima[ch]);
        spins_[ch] = new QSpinBox(this);
        spins_[ch]->setRange(0, maxima[ch]);
        grid->addWidget(label, ch, 1);
        grid->addWidget(sliders_[ch], ch, 2);
        grid->addWidget(spins_[ch], ch, 3);
        connect(sliders_[ch], &QSlider::valueChanged, this, [this, ch](int v) {
            if (updating_) return;
            {
                const QSignalBlocker b(spins_[ch]);
                spins_[ch]->setValue(v);
            }
            fromControls();
        });
        connect(spins_[ch], &QSpinBox::valueChanged, this, [this, ch](int v) {
            if (updating_) return;
            {
                const QSignalBlocker b(sliders_[ch]);
                sliders_[ch]->setValue(v);
            }
            fromControls();
        });
        connect(sliders_[ch], &QSlider::sliderReleased, this, &ColorPicker::editFinished);
        connect(spins_[ch], &QSpinBox::editingFinished, this, &ColorPicker::editFinished);
    }
    grid->setColumnStretch(2, 1);
    connect(swatch_, &QToolButton::clicked, this, &ColorPicker::openDialog);
    showColor(color_);
}

void ColorPicker::setColor(const QColor& c) {
    // Re-showing the colour just edited would snap the sliders to the HSL of the rounded RGB
    // (hue jumps at low saturation) while the user drags them.
    if (c == color_ && c.isValid()) return;
    showColor(c);
}

void ColorPicker::showColor(const QColor& c) {
    color_ = c;
    updating_ = true;
    const QColor hsl = c.toHsl();
    const int values[4] = {std::max(0, hsl.hslHue()), hsl.hslSaturation(), hsl.lightness(), c.alpha()};
    for (int ch = 0; ch < 4; ++ch) {
        sliders_[ch]->setValue(values[ch]);
        spins_[ch]->setValue(values[ch]);
    }
    updating_ = false;
    if (dialog_ && dialog_->isVisible()) {
        const QSignalBlocker b(dialog_);
        dialog_->setCurrentColor(c);
    }
    updateSwatch();
}

void ColorPicker::fromControls() {
    color_ = QColor::fromHsl(sliders_[Hue]->value(), sliders_[Saturation]->value(), sliders_[Lightness]->value(),
                             sliders_[Alpha]->value());
    updateSwatch();
    emit colorEdited(color_);
}

void ColorPicker::updateSwatch() { swatch_->setIcon(QIcon(swatchPixmap(color_, swatch_->iconSize()))); }

void ColorPicker::openDialog() {
    if (!dialog_) {
        dialog_ = new QColorDialog(this);
        dialog_->setOptions(QColorDialog::ShowAlphaChannel | QColorDialog::DontUseNativeDialog);
        dialog_->setWindowTitle(tr("Colour"));
        connect(dialog_, &QColorDialog::currentColorChanged, this, [this](const QColor& c) {
            if (!isEnabled()) return;
            setColor(c);
            emit colorEdited(c);
        });
        connect(dialog_, &QColorDialog::finished, this, [this](int result) {
            if (result == QDialog::Rejected && initialDialogColor_.isValid() && initialDialogColor_ != color_) {
                setColor(initialDialogColor_);
                emit colorEdited(initialDialogColor_);
            }
            emit editFinished();
        });
    }
    initialDialogColor_ = color_;
    {
        const QSignalBlocker b(dialog_);
        dialog_->setCurrentColor(color_);
    }
    dialog_->open();
}

} // namespace mvr::ui
