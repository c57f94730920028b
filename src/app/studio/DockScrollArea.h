#pragma once
// A dock's content in a scroll area that keeps the content at least at its minimum size at every
// step. A QScrollArea with widgetResizable sizes its widget when the area is resized or re-laid
// out; a minimum that changes in the widget's own resizeEvent (the TF editor makes its canvas as
// tall as the dock is wide) or when panels appear (a region selected) is only caught up with a
// few event-loop rounds later. In between the content was laid out below its minimum — the rows
// under the canvas squeezed into it, the last ones cut off — and that is what a frame painted
// then (or mvr-studio --screenshot) showed. Here the area settles at once: after its own resize,
// and when the content asks for a new layout, a content below its minimum is laid out again.
#include <QScrollArea>

namespace mvr::studio {

class DockScrollArea : public QScrollArea {
    Q_OBJECT
public:
    // verticalBarAlwaysOn: for content whose minimum height follows the viewport's width (the TF
    // canvas is square), so showing the bar cannot change the width and re-lay out in a loop.
    explicit DockScrollArea(QWidget* content, bool verticalBarAlwaysOn = false, QWidget* parent = nullptr);

protected:
    bool eventFilter(QObject* o, QEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;

private:
    void settle(); // the content below its minimum: lay the area out again (a few rounds at most)
    bool pending_ = false, settling_ = false;
};

} // namespace mvr::studio
