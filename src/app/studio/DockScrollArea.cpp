#include "DockScrollArea.h"

#include <QEvent>
#include <QLayout>
#include <QTimer>

namespace mvr::studio {

DockScrollArea::DockScrollArea(QWidget* content, bool verticalBarAlwaysOn, QWidget* parent) : QScrollArea(parent) {
    setWidget(content);
    setWidgetResizable(true);
    setFrameShape(QFrame::NoFrame);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
    setVerticalScrollBarPolicy(verticalBarAlwaysOn ? Qt::ScrollBarAlwaysOn : Qt::ScrollBarAsNeeded);
    content->installEventFilter(this);
}

void DockScrollArea::settle() {
    if (settling_) return;
    settling_ = true;
    for (int round = 0; round < 3; ++round) {
        QWidget* c = widget();
        if (!c) break;
        if (QLayout* l = c->layout()) l->activate(); // a minimum changed in a resizeEvent is known now
        const QSize min = c->minimumSizeHint().expandedTo(c->minimumSize());
        if (c->width() >= min.width() && c->height() >= min.height()) break;
        QEvent request(QEvent::LayoutRequest); // QScrollArea sizes its widget to at least the minimum
        QScrollArea::event(&request);
    }
    settling_ = false;
}

void DockScrollArea::resizeEvent(QResizeEvent* e) {
    QScrollArea::resizeEvent(e); // resizes the content, whose resizeEvent may raise its minimum
    settle();
}

bool DockScrollArea::eventFilter(QObject* o, QEvent* e) {
    if (o == widget() && e->type() == QEvent::LayoutRequest) {
        settle();
    } else if (o == widget() && e->type() == QEvent::Resize && !pending_) {
        // Resized from elsewhere: its resizeEvent has not run yet, so check once it has.
        pending_ = true;
        QTimer::singleShot(0, this, [this] {
            pending_ = false;
            settle();
        });
    }
    return QScrollArea::eventFilter(o, e);
}

} // namespace mvr::studio
