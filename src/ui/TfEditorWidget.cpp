#include "ui/TfEditorWidget.h"

#include "ui/ColorPicker.h"
#include "ui/QtConvert.h"
#include "ui/RegionListWidget.h"
#include "ui/SceneDocument.h"
#include "ui/TfCanvas.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QSignalBlocker>
#include <QStandardItemModel>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPushButton>
#include <QResizeEvent>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace mvr::ui {

namespace {
// Undo merge keys: consecutive changes of one control collapse into one step.
constexpr int kColorKey = 10;
constexpr int kGradientKeyBase = 20; // + field
constexpr int kGlobalAlphaKey = 40;
constexpr int kPreviewSide = 84;

QPixmap gradientPreviewPixmap(const TfRegion* r) {
    QImage img(kPreviewSide, kPreviewSide, QImage::Format_ARGB32);
    const int cell = 7;
    for (int y = 0; y < kPreviewSide; ++y)
        for (int x = 0; x < kPreviewSide; ++x) {
            const int bg = ((x / cell + y / cell) % 2) ? 205 : 250;
            QColor out(bg, bg, bg);
            if (r) {
                // Region-local (s, t), t up: the factor the gradient multiplies the region's alpha
                // by, shown at full strength so the ramp stays visible for faint regions.
                const double s = (x + 0.5) / kPreviewSide, t = 1.0 - (y + 0.5) / kPreviewSide;
                const double a = r->gradient.factor(s, t);
                const QColor c = opaque(r->color);
                out = QColor(int(std::lround(c.red() * a + bg * (1 - a))), int(std::lround(c.green() * a + bg * (1 - a))),
                             int(std::lround(c.blue() * a + bg * (1 - a))));
            }
            img.setPixel(x, y, out.rgb());
        }
    return QPixmap::fromImage(img);
}
} // namespace

TfEditorWidget::TfEditorWidget(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(4, 4, 4, 4);
    root->setSpacing(4);

    // Tool bar.
    auto* bar = new QHBoxLayout;
    rectTool_ = new QToolButton(this);
    rectTool_->setText(tr("▭ Rect"));
    rectTool_->setToolTip(tr("Draw rectangles (R)"));
    lassoTool_ = new QToolButton(this);
    lassoTool_->setText(tr("✎ Lasso"));
    lassoTool_->setToolTip(tr("Draw freehand lassos (L)"));
    for (QToolButton* b : {rectTool_, lassoTool_}) {
        b->setCheckable(true);
        b->setAutoRaise(true);
        b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    }
    rectTool_->setChecked(true);
    auto* tools = new QButtonGroup(this);
    tools->setExclusive(true);
    tools->addButton(rectTool_);
    tools->addButton(lassoTool_);
    displayBox_ = new QComboBox(this);
    displayBox_->addItem(tr("Density"));
    displayBox_->addItem(tr("Points"));
    displayBox_->setToolTip(tr("Embedding display (points for N ≤ %1)").arg(kMaxPointsDisplay));
    colorMapBox_ = new QComboBox(this);
    colorMapBox_->addItem(QStringLiteral("viridis"));
    colorMapBox_->addItem(QStringLiteral("magma"));
    colorMapBox_->setToolTip(tr("Colour map of the log density"));
    for (QComboBox* b : {displayBox_, colorMapBox_}) {
        // Narrow docks: the boxes shrink to a few characters rather than widening the editor.
        b->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        b->setMinimumContentsLength(6);
    }
    maskedBox_ = new QCheckBox(tr("Masked"), this);
    maskedBox_->setToolTip(tr("Show the masked (background) voxels in the embedding, grey. They are left out of the "
                              "density and of region voxel counts, and are never rendered."));
    auto* undo = new QToolButton(this);
    undo->setText(tr("↶"));
    undo->setToolTip(tr("Undo (Ctrl+Z)"));
    auto* redo = new QToolButton(this);
    redo->setText(tr("↷"));
    redo->setToolTip(tr("Redo (Ctrl+Shift+Z)"));
    for (QToolButton* b : {undo, redo}) b->setAutoRaise(true);
    bar->addWidget(rectTool_);
    bar->addWidget(lassoTool_);
    bar->addSpacing(8);
    bar->addWidget(displayBox_);
    bar->addWidget(colorMapBox_);
    bar->addStretch(1);
    bar->addWidget(undo);
    bar->addWidget(redo);
    root->addLayout(bar);

    canvas_ = new TfCanvas(doc_, this);
    root->addWidget(canvas_, 1);
    hoverLabel_ = new QLabel(this);
    hoverLabel_->setMinimumHeight(hoverLabel_->fontMetrics().height() + 2);
    hoverLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    hoverLabel_->setText(hoverHint());
    auto* below = new QHBoxLayout;
    below->addWidget(hoverLabel_, 1);
    below->addWidget(maskedBox_);
    root->addLayout(below);

    regionList_ = new RegionListWidget(doc_, canvas_, this);
    root->addWidget(regionList_);

    // Selected region: colour and delete.
    regionBox_ = new QGroupBox(tr("Region"), this);
    auto* regionLayout = new QVBoxLayout(regionBox_);
    regionLayout->setContentsMargins(6, 4, 6, 6);
    auto* regionHeader = new QHBoxLayout;
    regionLabel_ = new QLabel(regionBox_);
    deleteButton_ = new QPushButton(tr("Delete"), regionBox_);
    deleteButton_->setToolTip(tr("Delete the selected region (Delete)"));
    regionHeader->addWidget(regionLabel_, 1);
    regionHeader->addWidget(deleteButton_);
    regionLayout->addLayout(regionHeader);
    picker_ = new ColorPicker(regionBox_);
    regionLayout->addWidget(picker_);
    root->addWidget(regionBox_);

    // Alpha gradient of the selected region.
    gradientBox_ = new QGroupBox(tr("Alpha gradient"), this);
    auto* g = new QGridLayout(gradientBox_);
    g->setContentsMargins(6, 4, 6, 6);
    g->setVerticalSpacing(2);
    gradEnabled_ = new QCheckBox(tr("Use gradient"), gradientBox_);
    gradType_ = new QComboBox(gradientBox_);
    gradType_->addItem(tr("Band"));
    gradType_->addItem(tr("Radial"));
    g->addWidget(gradEnabled_, 0, 0, 1, 2);
    g->addWidget(gradType_, 0, 2, 1, 2);
    const char* labels[4] = {QT_TR_NOOP("X offset"), QT_TR_NOOP("Y offset"), QT_TR_NOOP("Width"), QT_TR_NOOP("Height")};
    for (int f = 0; f < 4; ++f) {
        auto* spin = new QDoubleSpinBox(gradientBox_);
        spin->setDecimals(2);
        if (f < 2) {
            spin->setRange(-1.0, 1.0);
            spin->setSingleStep(0.05);
        } else {
            spin->setRange(0.1, 5.0);
            spin->setSingleStep(0.1);
        }
        gradSpins_[f] = spin;
        g->addWidget(new QLabel(tr(labels[f]), gradientBox_), 1 + f / 2, (f % 2) * 2);
        g->addWidget(spin, 1 + f / 2, (f % 2) * 2 + 1);
    }
    gradRotation_ = new QSpinBox(gradientBox_);
    gradRotation_->setRange(0, 90);
    gradRotation_->setSuffix(QStringLiteral("°"));
    g->addWidget(new QLabel(tr("Rotation"), gradientBox_), 3, 0);
    g->addWidget(gradRotation_, 3, 1);
    gradPreview_ = new QLabel(gradientBox_);
    gradPreview_->setFixedSize(kPreviewSide, kPreviewSide);
    gradPreview_->setToolTip(tr("The gradient's alpha factor across the region's bounding box"));
    g->addWidget(gradPreview_, 0, 4, 4, 1, Qt::AlignCenter);
    g->setColumnStretch(1, 1);
    g->setColumnStretch(3, 1);
    root->addWidget(gradientBox_);

    // Global alpha (docs/decisions.md D17).
    auto* globalRow = new QHBoxLayout;
    globalEnabled_ = new QCheckBox(tr("Global alpha"), this);
    globalEnabled_->setToolTip(tr("Replace every region's alpha by one value (gradients still apply)"));
    globalSlider_ = new QSlider(Qt::Horizontal, this);
    globalSlider_->setRange(0, 255);
    globalValue_ = new QSpinBox(this);
    globalValue_->setRange(0, 255);
    globalRow->addWidget(globalEnabled_);
    globalRow->addWidget(globalSlider_, 1);
    globalRow->addWidget(globalValue_);
    root->addLayout(globalRow);

    // Wiring: tools.
    connect(rectTool_, &QToolButton::toggled, this, [this](bool on) {
        if (on) canvas_->setTool(TfCanvas::Tool::Rectangle);
    });
    connect(lassoTool_, &QToolButton::toggled, this, [this](bool on) {
        if (on) canvas_->setTool(TfCanvas::Tool::Lasso);
    });
    connect(canvas_, &TfCanvas::toolChanged, this, [this](TfCanvas::Tool t) {
        (t == TfCanvas::Tool::Rectangle ? rectTool_ : lassoTool_)->setChecked(true);
    });
    connect(maskedBox_, &QCheckBox::toggled, canvas_, &TfCanvas::setShowMasked);
    connect(doc_, &SceneDocument::dataChanged, this, [this] { maskedBox_->setEnabled(canvas_->hasMask()); });
    maskedBox_->setEnabled(canvas_->hasMask());
    connect(displayBox_, &QComboBox::currentIndexChanged, this, [this](int i) {
        canvas_->setDisplay(i == 1 ? TfCanvas::Display::Points : TfCanvas::Display::Density);
    });
    // The box shows what the canvas shows: large embeddings fall back to density, and "Points"
    // is offered only where it can be drawn.
    auto showDisplay = [this](TfCanvas::Display shown, bool points) {
        const QSignalBlocker block(displayBox_);
        displayBox_->setCurrentIndex(shown == TfCanvas::Display::Points ? 1 : 0);
        if (auto* m = qobject_cast<QStandardItemModel*>(displayBox_->model()))
            if (QStandardItem* item = m->item(1)) item->setEnabled(points);
    };
    connect(canvas_, &TfCanvas::displayChanged, this, showDisplay);
    showDisplay(canvas_->display(), canvas_->pointsAvailable());
    connect(colorMapBox_, &QComboBox::currentIndexChanged, this,
            [this](int i) { canvas_->setColorMap(i == 1 ? ColorMap::Magma : ColorMap::Viridis); });
    connect(undo, &QToolButton::clicked, doc_->undoStack(), &QUndoStack::undo);
    connect(redo, &QToolButton::clicked, doc_->undoStack(), &QUndoStack::redo);
    connect(doc_->undoStack(), &QUndoStack::canUndoChanged, undo, &QToolButton::setEnabled);
    connect(doc_->undoStack(), &QUndoStack::canRedoChanged, redo, &QToolButton::setEnabled);
    undo->setEnabled(false);
    redo->setEnabled(false);
    // The read-out is the canvas's, never an older one: after a delete, an undo or another scene
    // it names only regions that exist (the canvas re-reads it on every TF change).
    connect(canvas_, &TfCanvas::hoverTextChanged, this,
            [this](const QString& t) { hoverLabel_->setText(t.isEmpty() ? hoverHint() : t); });

    // Selected region's colour.
    connect(picker_, &ColorPicker::colorEdited, this, [this](const QColor& c) {
        const int i = canvas_->selectedRegion();
        if (i < 0) return;
        doc_->editTf(tr("Recolour region"), [&](TransferFunction& tf) { tf.setRegionColor(i, toRgba(c)); }, kColorKey);
    });
    connect(picker_, &ColorPicker::editFinished, doc_, &SceneDocument::endMerge);
    connect(deleteButton_, &QPushButton::clicked, this, [this] {
        const int i = canvas_->selectedRegion();
        if (i < 0) return;
        canvas_->setSelectedRegion(-1);
        doc_->editTf(tr("Delete region"), [i](TransferFunction& tf) { tf.removeRegion(i); });
    });

    // Gradient: each control edits only its own field, so the others keep their exact values.
    connect(gradEnabled_, &QCheckBox::toggled, this, [this] { editGradient(kGradientKeyBase + 8); });
    connect(gradType_, &QComboBox::currentIndexChanged, this, [this] { editGradient(kGradientKeyBase + 9); });
    for (int f = 0; f < 4; ++f) {
        connect(gradSpins_[f], &QDoubleSpinBox::valueChanged, this, [this, f] { editGradient(kGradientKeyBase + f); });
        connect(gradSpins_[f], &QDoubleSpinBox::editingFinished, doc_, &SceneDocument::endMerge);
    }
    connect(gradRotation_, &QSpinBox::valueChanged, this, [this] { editGradient(kGradientKeyBase + 4); });
    connect(gradRotation_, &QSpinBox::editingFinished, doc_, &SceneDocument::endMerge);

    // Global alpha.
    connect(globalEnabled_, &QCheckBox::toggled, this, [this] { editGlobalAlpha(kGlobalAlphaKey + 1); });
    connect(globalSlider_, &QSlider::valueChanged, this, [this](int v) {
        if (updating_) return;
        {
            const QSignalBlocker b(globalValue_);
            globalValue_->setValue(v);
        }
        editGlobalAlpha(kGlobalAlphaKey);
    });
    connect(globalValue_, &QSpinBox::valueChanged, this, [this](int v) {
        if (updating_) return;
        {
            const QSignalBlocker b(globalSlider_);
            globalSlider_->setValue(v);
        }
        editGlobalAlpha(kGlobalAlphaKey);
    });
    connect(globalSlider_, &QSlider::sliderReleased, doc_, &SceneDocument::endMerge);

    connect(canvas_, &TfCanvas::selectionChanged, this, [this] { refreshSelection(); });
    connect(doc_, &SceneDocument::tfChanged, this, [this] {
        refreshSelection();
        refreshGlobalAlpha();
    });
    refreshSelection();
    refreshGlobalAlpha();
}

QString TfEditorWidget::hoverHint() { return tr("Drag to draw a region; R / L switch tools."); }

void TfEditorWidget::resizeEvent(QResizeEvent* e) {
    QWidget::resizeEvent(e);
    // The canvas is the main work surface: square at the editor's full width (up to 720 px), so in
    // a short dock the panels below scroll instead of squeezing it.
    // Only inside a scroll area (mvr-studio's dock): a host that lays the editor out itself (the
    // ManiVault view) keeps the canvas's own minimum.
    QWidget* viewport = parentWidget();
    if (!viewport || !qobject_cast<QScrollArea*>(viewport->parentWidget())) return;
    const int side = std::clamp(std::min(width(), viewport->width()) - 8, 160, 720);
    if (canvas_->minimumHeight() == side) return;
    canvas_->setMinimumHeight(side);
    // The scroll area checked the editor's minimum before this resize event raised it: grow to
    // the new minimum now (the scroll area then re-sizes the editor and shows its scroll bar;
    // else the editor stays squeezed in a tall dock, the canvas under the read-out, until the
    // next layout pass).
    const int h = minimumSizeHint().height();
    if (height() < h) resize(width(), h);
}

void TfEditorWidget::editGradient(int mergeKey) {
    if (updating_) return;
    const int i = canvas_->selectedRegion();
    if (i < 0) return;
    AlphaGradient g = doc_->tf().region(i).gradient;
    switch (mergeKey - kGradientKeyBase) {
    case XOffset: g.xOffset = gradSpins_[XOffset]->value(); break;
    case YOffset: g.yOffset = gradSpins_[YOffset]->value(); break;
    case Width: g.width = gradSpins_[Width]->value(); break;
    case Height: g.height = gradSpins_[Height]->value(); break;
    case 4: g.rotationDeg = gradRotation_->value(); break;
    case 8: g.enabled = gradEnabled_->isChecked(); break;
    case 9: g.type = gradType_->currentIndex() == 1 ? GradientType::Radial : GradientType::Band; break;
    default: return;
    }
    doc_->editTf(tr("Change gradient"), [&](TransferFunction& tf) { tf.setRegionGradient(i, g); }, mergeKey);
}

void TfEditorWidget::editGlobalAlpha(int mergeKey) {
    if (updating_) return;
    GlobalAlpha ga = doc_->tf().globalAlpha();
    if (mergeKey == kGlobalAlphaKey + 1)
        ga.enabled = globalEnabled_->isChecked();
    else
        ga.value = float(globalValue_->value()) / 255.f;
    doc_->editTf(tr("Change global alpha"), [&](TransferFunction& tf) { tf.setGlobalAlpha(ga); }, mergeKey);
}

void TfEditorWidget::refreshSelection() {
    const int i = canvas_->selectedRegion();
    const TransferFunction& tf = doc_->tf();
    const bool has = i >= 0 && i < tf.regionCount();
    regionBox_->setEnabled(has);
    gradientBox_->setEnabled(has);
    updating_ = true;
    if (has) {
        const TfRegion& r = tf.region(i);
        regionLabel_->setText(tr("Region %1%2 · material %1").arg(i + 1).arg(r.name.empty() ? QString()
                                                                                           : QStringLiteral(" “%1”").arg(qstr(r.name))));
        picker_->setColor(toQColor(r.color));
        const AlphaGradient& g = r.gradient;
        const QSignalBlocker b0(gradEnabled_), b1(gradType_), b2(gradSpins_[0]), b3(gradSpins_[1]), b4(gradSpins_[2]),
            b5(gradSpins_[3]), b6(gradRotation_);
        gradEnabled_->setChecked(g.enabled);
        gradType_->setCurrentIndex(g.type == GradientType::Radial ? 1 : 0);
        gradSpins_[XOffset]->setValue(g.xOffset);
        gradSpins_[YOffset]->setValue(g.yOffset);
        gradSpins_[Width]->setValue(g.width);
        gradSpins_[Height]->setValue(g.height);
        gradRotation_->setValue(int(std::lround(g.rotationDeg)));
        for (int f = 0; f < 4; ++f) gradSpins_[f]->setEnabled(g.enabled);
        gradType_->setEnabled(g.enabled);
        gradRotation_->setEnabled(g.enabled);
    } else {
        // Nothing selected (also after another scene was opened): the disabled controls show
        // the defaults of a new region, never the values of a region that is gone.
        regionLabel_->setText(tr("No region selected"));
        picker_->setColor(toQColor(TfRegion().color));
        const AlphaGradient g;
        const QSignalBlocker b0(gradEnabled_), b1(gradType_), b2(gradSpins_[0]), b3(gradSpins_[1]), b4(gradSpins_[2]),
            b5(gradSpins_[3]), b6(gradRotation_);
        gradEnabled_->setChecked(false);
        gradType_->setCurrentIndex(g.type == GradientType::Radial ? 1 : 0);
        gradSpins_[XOffset]->setValue(g.xOffset);
        gradSpins_[YOffset]->setValue(g.yOffset);
        gradSpins_[Width]->setValue(g.width);
        gradSpins_[Height]->setValue(g.height);
        gradRotation_->setValue(int(std::lround(g.rotationDeg)));
    }
    updating_ = false;
    refreshPreview();
}

void TfEditorWidget::refreshGlobalAlpha() {
    const GlobalAlpha& ga = doc_->tf().globalAlpha();
    updating_ = true;
    const QSignalBlocker b0(globalEnabled_), b1(globalSlider_), b2(globalValue_);
    globalEnabled_->setChecked(ga.enabled);
    const int v = int(std::lround(ga.value * 255.f));
    globalSlider_->setValue(v);
    globalValue_->setValue(v);
    globalSlider_->setEnabled(ga.enabled);
    globalValue_->setEnabled(ga.enabled);
    updating_ = false;
}

void TfEditorWidget::refreshPreview() {
    const int i = canvas_->selectedRegion();
    const TransferFunction& tf = doc_->tf();
    const TfRegion* r = i >= 0 && i < tf.regionCount() ? &tf.region(i) : nullptr;
    gradPreview_->setPixmap(gradientPreviewPixmap(r));
}

} // namespace mvr::ui
