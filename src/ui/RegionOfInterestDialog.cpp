#include "ui/RegionOfInterestDialog.h"

#include "ui/RegionOfInterestLoader.h"
#include "ui/RegionOfInterestView.h"
#include "ui/SceneDocument.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace mvr::ui {

namespace {
const char* const kAxis[3] = {"x", "y", "z"};
}

RegionOfInterestDialog::RegionOfInterestDialog(RegionOfInterestLoader* loader, QWidget* parent)
    : QDialog(parent), loader_(loader), frame_(loader->frame()) {
    setWindowTitle(tr("Load region"));
    const Scene& s = loader_->document()->scene();
    auto* top = new QHBoxLayout(this);
    view_ = new RegionOfInterestView(this);
    top->addWidget(view_, 1);
    auto* side = new QVBoxLayout;
    top->addLayout(side);

    auto* form = new QFormLayout;
    side->addLayout(form);
    const QString shownText = RegionOfInterestLoader::describe(s.region, s.volume ? s.volume->size() : VolumeSize{});
    auto* shown = new QLabel(tr("Shown: %1").arg(shownText), this);
    shown->setWordWrap(true);
    form->addRow(shown);
    channel_ = new QComboBox(this);
    const int dims = s.volume ? s.volume->dims() : 0;
    for (int k = 0; k < dims; ++k) channel_->addItem(QString::fromStdString(s.volume->dimensionName(k)));
    channel_->setToolTip(tr("The channel whose maximum along z the picture shows"));
    form->addRow(tr("Projection of"), channel_);

    auto* grid = new QGridLayout;
    grid->addWidget(new QLabel(tr("from"), this), 0, 1);
    grid->addWidget(new QLabel(tr("to (exclusive)"), this), 0, 2);
    for (int a = 0; a < 3; ++a) {
        const RegionAxis& ax = frame_.axis[a];
        lo_[a] = new QSpinBox(this);
        hi_[a] = new QSpinBox(this);
        lo_[a]->setObjectName(QStringLiteral("roi-%1-min").arg(QLatin1String(kAxis[a])));
        hi_[a]->setObjectName(QStringLiteral("roi-%1-max").arg(QLatin1String(kAxis[a])));
        lo_[a]->setRange(ax.lo, ax.lastStart());
        hi_[a]->setRange(ax.lo + 1, ax.top);
        lo_[a]->setValue(ax.lo);
        hi_[a]->setValue(ax.top);
        if (ax.toEnd) hi_[a]->setToolTip(tr("%1 = to the file's end").arg(ax.top));
        grid->addWidget(new QLabel(QLatin1String(kAxis[a]), this), a + 1, 0);
        grid->addWidget(lo_[a], a + 1, 1);
        grid->addWidget(hi_[a], a + 1, 2);
        for (QSpinBox* b : {lo_[a], hi_[a]})
            connect(b, &QSpinBox::valueChanged, this, [this] { syncFromSpins(); });
    }
    form->addRow(new QLabel(tr("Box in file voxels (full resolution)"), this));
    form->addRow(grid);

    level_ = new QSpinBox(this);
    level_->setRange(1, VolumeRegion::kMaxDownsample);
    level_->setValue(1);
    level_->setPrefix(tr("f = "));
    level_->setToolTip(tr("Keep every f-th voxel per axis (1 = full resolution); the shown level is f = %1")
                           .arg(s.region.downsample));
    form->addRow(tr("Level"), level_);
    connect(level_, &QSpinBox::valueChanged, this, [this] { updateEstimate(); });
    estimate_ = new QLabel(this);
    estimate_->setWordWrap(true);
    form->addRow(estimate_);

    progress_ = new QProgressBar(this);
    progress_->setRange(0, 0); // loadSceneData reports no fraction: a busy bar with the stage
    progress_->setVisible(false);
    side->addWidget(progress_);
    message_ = new QLabel(this);
    message_->setWordWrap(true);
    message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    side->addWidget(message_);
    side->addStretch(1);

    auto* buttons = new QDialogButtonBox(this);
    load_ = buttons->addButton(tr("Load"), QDialogButtonBox::AcceptRole);
    cancel_ = buttons->addButton(tr("Cancel loading"), QDialogButtonBox::ActionRole);
    close_ = buttons->addButton(QDialogButtonBox::Close);
    cancel_->setEnabled(false);
    load_->setDefault(true);
    side->addWidget(buttons);
    connect(load_, &QPushButton::clicked, this, &RegionOfInterestDialog::startLoad);
    connect(cancel_, &QPushButton::clicked, loader_, &RegionOfInterestLoader::cancel);
    connect(close_, &QPushButton::clicked, this, &QDialog::reject);
    // Closing the dialog (Close, Escape) while loading abandons the load.
    connect(this, &QDialog::rejected, loader_, [this] {
        if (loader_->busy()) loader_->cancel();
    });

    connect(view_, &RegionOfInterestView::boxDragged, this, [this](int x0, int x1, int y0, int y1) {
        setBox({x0, y0, lo_[2]->value()}, {x1, y1, hi_[2]->value()});
    });
    connect(channel_, &QComboBox::currentIndexChanged, this, [this] { updateProjection(); });
    connect(loader_, &RegionOfInterestLoader::busyChanged, this, &RegionOfInterestDialog::setBusy);
    connect(loader_, &RegionOfInterestLoader::stageChanged, message_, &QLabel::setText);
    connect(loader_, &RegionOfInterestLoader::finished, this, [this](bool ok, const QString& msg) {
        message_->setText(ok ? tr("Shown: %1").arg(msg) : tr("Cannot load the region: %1").arg(msg));
        if (ok) accept();
    });

    const QString why = loader_->unavailableReason();
    if (!why.isEmpty()) {
        message_->setText(why);
        load_->setEnabled(false);
    }
    syncFromSpins();
}

VolumeRegion RegionOfInterestDialog::region() const {
    glm::ivec3 lo, hi;
    for (int a = 0; a < 3; ++a) lo[a] = lo_[a]->value(), hi[a] = hi_[a]->value();
    return regionFromBox(frame_, lo, hi, level_->value());
}

void RegionOfInterestDialog::setBox(glm::ivec3 lo, glm::ivec3 hi) {
    const VolumeRegion r = regionFromBox(frame_, lo, hi, 1);
    for (int a = 0; a < 3; ++a) {
        const QSignalBlocker b1(lo_[a]), b2(hi_[a]);
        lo_[a]->setValue(r.min[a]);
        hi_[a]->setValue(r.max[a] < 0 ? frame_.axis[a].top : r.max[a]);
    }
    syncFromSpins();
}

void RegionOfInterestDialog::setLevel(int f) { level_->setValue(f); }

void RegionOfInterestDialog::syncFromSpins() {
    // A start past its end moves the end (the spin boxes' ranges keep both inside the frame).
    for (int a = 0; a < 3; ++a)
        if (hi_[a]->value() <= lo_[a]->value()) {
            const QSignalBlocker b(hi_[a]);
            hi_[a]->setValue(lo_[a]->value() + 1);
        }
    view_->setBox(lo_[0]->value(), hi_[0]->value(), lo_[1]->value(), hi_[1]->value());
    updateProjection();
    updateEstimate();
}

void RegionOfInterestDialog::updateProjection() {
    const Scene& s = loader_->document()->scene();
    if (!s.volume) return;
    // The shown z slices whose blocks meet [z0, z1).
    const RegionAxis& az = frame_.axis[2];
    const int z0 = int(std::floor(az.fromFile(lo_[2]->value())));
    const int z1 = int(std::ceil(az.fromFile(hi_[2]->value())));
    const int ch = std::max(0, channel_->currentIndex());
    if (z0 == shownZ0_ && z1 == shownZ1_ && ch == shownChannel_) return;
    shownZ0_ = z0, shownZ1_ = z1, shownChannel_ = ch;
    const VolumeSize sz = s.volume->size();
    const std::vector<float> mip = projectMax(*s.volume, ch, z0, z1);
    float mn = mip.empty() ? 0.f : mip[0], mx = mn;
    for (float v : mip) mn = std::min(mn, v), mx = std::max(mx, v);
    const float scale = mx > mn ? 255.f / (mx - mn) : 0.f;
    QImage img(sz.x, sz.y, QImage::Format_Grayscale8);
    for (int y = 0; y < sz.y; ++y) {
        uchar* row = img.scanLine(y);
        for (int x = 0; x < sz.x; ++x)
            row[x] = uchar(std::clamp((mip[std::size_t(x) + std::size_t(y) * std::size_t(sz.x)] - mn) * scale, 0.f, 255.f));
    }
    view_->setProjection(img, frame_);
}

QString RegionOfInterestDialog::estimateText() const { return estimate_->text(); }
QString RegionOfInterestDialog::messageText() const { return message_->text(); }

void RegionOfInterestDialog::updateEstimate() {
    const Scene& s = loader_->document()->scene();
    const VolumeRegion r = region();
    const VolumeSize out = regionResultSize(frame_, r);
    const bool approx = frame_.axis[0].f > 1 && (r.max.x < 0 || r.max.y < 0 || r.max.z < 0); // extent known to within f
    const int dims = s.volume ? s.volume->dims() : 0;
    estimate_->setText(tr("Result: %1×%2×%3 = %4 voxels%5, %6 in memory (%7 values + embedding point%8 per voxel)")
                           .arg(out.x)
                           .arg(out.y)
                           .arg(out.z)
                           .arg(out.voxels())
                           .arg(approx ? tr(" (at most)") : QString())
                           .arg(QString::fromStdString(byteText(regionBytes(out, dims, s.volume && s.volume->hasMask()))))
                           .arg(dims)
                           .arg(s.volume && s.volume->hasMask() ? tr(" + mask byte") : QString()));
}

void RegionOfInterestDialog::startLoad() {
    QString error;
    if (!loader_->load(region(), &error)) message_->setText(error);
}

void RegionOfInterestDialog::setBusy(bool busy) {
    progress_->setVisible(busy);
    cancel_->setEnabled(busy);
    load_->setEnabled(!busy && loader_->unavailableReason().isEmpty());
    for (int a = 0; a < 3; ++a) lo_[a]->setEnabled(!busy), hi_[a]->setEnabled(!busy);
    level_->setEnabled(!busy);
    view_->setEnabled(!busy);
}

} // namespace mvr::ui
