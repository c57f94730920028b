#pragma once
// The progress of a progressive full-data run of a VolumeViewWidget: stage text, a progress bar
// and a Cancel button (VolumeViewWidget::cancelRun). Visible only while the view runs; a host
// puts it where it shows status (mvr-studio: the status bar).
#include <QWidget>

class QLabel;
class QProgressBar;
class QPushButton;

namespace mvr::ui {

class VolumeViewWidget;

class FullDataProgressWidget : public QWidget {
    Q_OBJECT
public:
    explicit FullDataProgressWidget(VolumeViewWidget* view, QWidget* parent = nullptr);

    // The view's stage for people: "index:add" → "Neighbour index: add", "positions" → "Searching
    // sample positions".
    static QString stageText(const QString& stage);

    QProgressBar* bar() const { return bar_; }
    QLabel* stageLabel() const { return stage_; }
    QPushButton* cancelButton() const { return cancel_; }

private:
    void setProgress(double fraction, const QString& stage);

    QLabel* stage_ = nullptr;
    QProgressBar* bar_ = nullptr;
    QPushButton* cancel_ = nullptr;
};

} // namespace mvr::ui
