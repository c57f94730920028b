#include "ui/FullDataProgressWidget.h"

#include "ui/VolumeViewWidget.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>

#include <algorithm>
#include <cmath>

namespace mvr::ui {

namespace {
constexpr int kBarSteps = 1000;
}

FullDataProgressWidget::FullDataProgressWidget(VolumeViewWidget* view, QWidget* parent) : QWidget(parent) {
    auto* row = new QHBoxLayout(this);
    row->setContentsMargins(0, 0, 0, 0);
    stage_ = new QLabel(this);
    bar_ = new QProgressBar(this);
    bar_->setRange(0, kBarSteps);
    bar_->setFixedWidth(160);
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setToolTip(tr("Stop the full-data run; the image computed so far stays"));
    row->addWidget(stage_);
    row->addWidget(bar_);
    row->addWidget(cancel_);
    setSizePolicy(QSizePolicy::Maximum, QSizePolicy::Preferred); // no wider than it needs
    connect(cancel_, &QPushButton::clicked, view, &VolumeViewWidget::cancelRun);
    connect(view, &VolumeViewWidget::progressChanged, this, &FullDataProgressWidget::setProgress);
    connect(view, &VolumeViewWidget::runningChanged, this, &QWidget::setVisible);
    setProgress(view->progress(), view->stage());
    setVisible(view->isRunning());
}

QString FullDataProgressWidget::stageText(const QString& stage) {
    if (stage == QLatin1String("index")) return tr("Neighbour index");
    if (stage.startsWith(QLatin1String("index:"))) return tr("Neighbour index: %1").arg(stage.mid(6));
    if (stage == QLatin1String("positions")) return tr("Searching sample positions");
    if (stage == QLatin1String("field")) return tr("Building the position field");
    return stage;
}

void FullDataProgressWidget::setProgress(double fraction, const QString& stage) {
    stage_->setText(stageText(stage));
    bar_->setValue(int(std::lround(std::clamp(fraction, 0.0, 1.0) * kBarSteps)));
}

} // namespace mvr::ui
