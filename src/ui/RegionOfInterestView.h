#pragma once
// The projection the region box of Volume ▸ Load region… is drawn on (RegionOfInterestDialog): an
// image of the shown volume (one pixel per shown voxel, x to the right, y down), scaled to fit with
// square voxels, and the x/y box in file voxels drawn over it. A left drag draws a new box; the
// coordinates are mapped through the RegionFrame (RegionOfInterest.h), so they are the file's
// full-resolution voxels whatever level is shown.
#include "ui/RegionOfInterest.h"

#include <QImage>
#include <QRectF>
#include <QWidget>

namespace mvr::ui {

class RegionOfInterestView : public QWidget {
    Q_OBJECT
public:
    explicit RegionOfInterestView(QWidget* parent = nullptr);

    // `image` has the shown volume's W×H pixels.
    void setProjection(const QImage& image, const RegionFrame& frame);
    // The box [x0, x1) × [y0, y1) in file voxels.
    void setBox(int x0, int x1, int y0, int y1);
    int boxX0() const { return x0_; }
    int boxX1() const { return x1_; }
    int boxY0() const { return y0_; }
    int boxY1() const { return y1_; }
    // Where the image is drawn, in widget pixels (its edges are the shown region's edges).
    QRectF imageRect() const;
    const QImage& image() const { return image_; }

    QSize sizeHint() const override { return {360, 360}; }
    QSize minimumSizeHint() const override { return {160, 160}; }

signals:
    // While and after a drag: the box in file voxels (x0 < x1, y0 < y1 where the drag allows).
    void boxDragged(int x0, int x1, int y0, int y1);

protected:
    void paintEvent(QPaintEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;

private:
    QPointF toFile(QPointF widgetPos) const; // file voxel coordinates (rounded) of a widget point
    void dragTo(QPointF pos);

    QImage image_;
    RegionFrame frame_;
    int x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
    bool dragging_ = false;
    QPointF pressFile_;
};

} // namespace mvr::ui
