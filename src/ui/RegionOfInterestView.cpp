#include "ui/RegionOfInterestView.h"

#include <QMouseEvent>
#include <QPainter>

#include <algorithm>

namespace mvr::ui {

RegionOfInterestView::RegionOfInterestView(QWidget* parent) : QWidget(parent) {
    setMouseTracking(false);
    setCursor(Qt::CrossCursor);
    setToolTip(tr("Drag to draw the region's x/y box (file voxels; the z range is set beside)."));
}

void RegionOfInterestView::setProjection(const QImage& image, const RegionFrame& frame) {
    image_ = image;
    frame_ = frame;
    update();
}

void RegionOfInterestView::setBox(int x0, int x1, int y0, int y1) {
    x0_ = x0, x1_ = x1, y0_ = y0, y1_ = y1;
    update();
}

QRectF RegionOfInterestView::imageRect() const {
    const double nx = frame_.axis[0].n, ny = frame_.axis[1].n;
    const double margin = 4.0;
    const double s = std::max(1e-6, std::min((width() - 2 * margin) / nx, (height() - 2 * margin) / ny));
    const double w = nx * s, h = ny * s;
    return {(width() - w) / 2.0, (height() - h) / 2.0, w, h};
}

QPointF RegionOfInterestView::toFile(QPointF p) const {
    const QRectF r = imageRect();
    const double cx = (p.x() - r.left()) / r.width() * frame_.axis[0].n;
    const double cy = (p.y() - r.top()) / r.height() * frame_.axis[1].n;
    return {double(frame_.axis[0].toFile(cx)), double(frame_.axis[1].toFile(cy))};
}

void RegionOfInterestView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), palette().window());
    const QRectF r = imageRect();
    if (!image_.isNull()) p.drawImage(r, image_);
    p.setPen(QPen(Qt::darkGray, 1));
    p.drawRect(r);
    // The box: file voxels → shown-voxel positions → widget pixels.
    const RegionAxis &ax = frame_.axis[0], &ay = frame_.axis[1];
    const auto wx = [&](int x) { return r.left() + ax.fromFile(x) / ax.n * r.width(); };
    const auto wy = [&](int y) { return r.top() + ay.fromFile(y) / ay.n * r.height(); };
    const QRectF box(QPointF(wx(x0_), wy(y0_)), QPointF(wx(x1_), wy(y1_)));
    p.setPen(QPen(QColor(255, 200, 0), 2));
    p.setBrush(QColor(255, 200, 0, 40));
    p.drawRect(box.intersected(r.adjusted(-1, -1, 1, 1)));
}

void RegionOfInterestView::mousePressEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton) return QWidget::mousePressEvent(e);
    dragging_ = true;
    pressFile_ = toFile(e->position());
    dragTo(e->position());
}

void RegionOfInterestView::mouseMoveEvent(QMouseEvent* e) {
    if (dragging_) dragTo(e->position());
}

void RegionOfInterestView::mouseReleaseEvent(QMouseEvent* e) {
    if (!dragging_ || e->button() != Qt::LeftButton) return QWidget::mouseReleaseEvent(e);
    dragTo(e->position());
    dragging_ = false;
}

void RegionOfInterestView::dragTo(QPointF pos) {
    const QPointF q = toFile(pos);
    const int ax = int(pressFile_.x()), bx = int(q.x()), ay = int(pressFile_.y()), by = int(q.y());
    setBox(std::min(ax, bx), std::max(ax, bx), std::min(ay, by), std::max(ay, by));
    emit boxDragged(x0_, x1_, y0_, y1_);
}

} // namespace mvr::ui
