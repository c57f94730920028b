#pragma once
// The lines of render/ViewOverlay.h (axes triad, bounding box, clip-plane outline) painted over the
// volume view: a transparent child of VolumeViewWidget that lets every mouse event through. It
// asks its provider for the segments (in device pixels of the view's frame) whenever it paints,
// so what it shows is never older than the view's camera and settings.
#include "render/ViewOverlay.h"

#include <QWidget>

#include <functional>
#include <vector>

namespace mvr::ui {

class ViewOverlayWidget : public QWidget {
public:
    using Provider = std::function<std::vector<OverlaySegment>()>;
    ViewOverlayWidget(Provider provider, QWidget* parent);

protected:
    void paintEvent(QPaintEvent* e) override;

private:
    Provider provider_;
};

} // namespace mvr::ui
