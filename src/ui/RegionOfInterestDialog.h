#pragma once
// Volume ▸ Load region…: the projection of the shown volume (the maximum along z of a channel over
// the chosen z range) with a draggable x/y box, the box and z range as numbers in the file's
// full-resolution voxels, the level to load (f = 1 is full resolution), the size and memory of
// the result, and Load with progress and Cancel (RegionOfInterestLoader). The dialog closes
// (accepted) when the region is shown; an error or a cancel keeps it open with the message.
#include "ui/RegionOfInterest.h"

#include <QDialog>
#include <QString>

#include <glm/vec3.hpp>

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace mvr::ui {

class RegionOfInterestLoader;
class RegionOfInterestView;

class RegionOfInterestDialog : public QDialog {
    Q_OBJECT
public:
    explicit RegionOfInterestDialog(RegionOfInterestLoader* loader, QWidget* parent = nullptr);

    // The region the controls describe (regionFromBox of the box, the z range and the level).
    VolumeRegion region() const;
    // Sets the box and z range [lo, hi) in file voxels (clamped as regionFromBox does).
    void setBox(glm::ivec3 lo, glm::ivec3 hi);
    void setLevel(int f);

    RegionOfInterestView* projectionView() const { return view_; }
    QSpinBox* levelBox() const { return level_; }
    QComboBox* channelBox() const { return channel_; }
    QPushButton* loadButton() const { return load_; }
    QPushButton* cancelButton() const { return cancel_; }
    QProgressBar* progressBar() const { return progress_; }
    QString estimateText() const;
    QString messageText() const;

public slots:
    void startLoad();

private:
    void syncFromSpins();
    void updateProjection();
    void updateEstimate();
    void setBusy(bool busy);

    RegionOfInterestLoader* loader_;
    RegionFrame frame_;
    RegionOfInterestView* view_ = nullptr;
    QComboBox* channel_ = nullptr;
    QSpinBox* lo_[3] = {};
    QSpinBox* hi_[3] = {};
    QSpinBox* level_ = nullptr;
    QLabel* estimate_ = nullptr;
    QLabel* message_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QPushButton* load_ = nullptr;
    QPushButton* cancel_ = nullptr;
    QPushButton* close_ = nullptr;
    int shownZ0_ = -1, shownZ1_ = -1, shownChannel_ = -1;
};

} // namespace mvr::ui
