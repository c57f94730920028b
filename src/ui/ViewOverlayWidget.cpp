#include "ui/ViewOverlayWidget.h"

#include <QPainter>
#include <QPen>

namespace mvr::ui {

ViewOverlayWidget::ViewOverlayWidget(Provider provider, QWidget* parent) : QWidget(parent), provider_(std::move(provider)) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAttribute(Qt::WA_NoSystemBackground);
    setFocusPolicy(Qt::NoFocus);
}

void ViewOverlayWidget::paintEvent(QPaintEvent*) {
    const std::vector<OverlaySegment> segs = provider_ ? provider_() : std::vector<OverlaySegment>{};
    if (segs.empty()) return;
    QPainter p(this);
    // Segments are in device pixels; the painter works in logical ones. No anti-aliasing: a line
    // has its colour exactly (the view's tests read it back).
    const double dpr = devicePixelRatioF();
    p.scale(1.0 / dpr, 1.0 / dpr);
    p.setRenderHint(QPainter::Antialiasing, false);
    for (const OverlaySegment& s : segs) {
        QPen pen(QColor(s.color[0], s.color[1], s.color[2]));
        pen.setWidthF(kOverlayLineWidth);
        pen.setCapStyle(Qt::FlatCap);
        p.setPen(pen);
        p.drawLine(QPointF(s.a.x, s.a.y), QPointF(s.b.x, s.b.y));
    }
}

} // namespace mvr::ui
