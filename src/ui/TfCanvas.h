#pragma once
// The painting surface of the TF editor (docs/decisions.md K2): the embedding (density or points)
// in a square plot with y up, the TF as the renderer sees it, and the regions with a 2 px
// outline (dashed: hidden), a delete handle and their number and name. Outside the plot and its
// handle margin: the axes' ranges and names below and left of it, the density legend (colour bar,
// voxels per bin on the map's log scale, 1 and the largest count labelled) right of it. Labels
// are placed where they cover no region outline, handle or other label (placedLabels()). Mouse: drag on empty space creates a rectangle or a lasso (tool
// R / L); a press on a region's delete handle deletes it, within 10 px of an edge resizes that edge
// (two at a corner), inside moves it. Keys: Delete/Backspace remove the selected region, Escape
// cancels a shape being drawn, Ctrl+Z / Ctrl+Shift+Z (or Ctrl+Y) undo/redo.
// Every edit goes to the SceneDocument's TF; one drag is one undo step.
#include "core/TransferFunction.h"
#include "ui/EmbeddingImage.h"

#include <QImage>
#include <QPainterPath>
#include <QPointF>
#include <QRandomGenerator>
#include <QRectF>
#include <QVector>
#include <QWidget>

#include <glm/vec2.hpp>

namespace mvr::ui {

class SceneDocument;

class TfCanvas : public QWidget {
    Q_OBJECT
public:
    enum class Tool { Rectangle, Lasso };
    enum class Display { Density, Points };
    static constexpr double kEdgeTolerance = 10.0; // px, for resizing
    static constexpr double kHandleSize = 10.0;    // px, the delete handle's side
    static constexpr double kMargin = 14.0;        // px around the plot square (room for handles)
    static constexpr double kMinDragPx = 3.0;      // smaller rectangles count as clicks
    static constexpr double kLegendBar = 10.0;     // px, width of the density colour bar
    // New region colours keep at least this CIELAB ΔE from every existing region colour while the
    // palette allows (RegionPalette.h); a colour closer than this is picked again.
    static constexpr double kMinColorDistance = 20.0;

    // A text the canvas draws and where (widget coordinates).
    struct Label {
        enum Kind { AxisRange, AxisName, Legend, RegionName };
        Kind kind;
        QString text;
        QRectF rect;
        int region = -1;       // RegionName: its region
        bool vertical = false; // drawn rotated 90° (reading upwards); rect is the rotated box
    };

    explicit TfCanvas(SceneDocument* doc, QWidget* parent = nullptr);

    // The plot square: the largest square that leaves kMargin all round and the axis and legend
    // strips outside that, centred in what is left. Normalised (u, v) ∈ [0,1]² maps to
    // x = left + u·side, y = top + (1 − v)·side.
    QRectF plotRect() const;
    QPointF toWidget(const glm::dvec2& uv) const;
    glm::dvec2 toNormalized(const QPointF& p) const;
    // The delete handle of region i: the kHandleSize square just outside its top-right corner.
    QRectF deleteHandle(int i) const;
    // Region i's outline as drawn (its stroke, for overlap tests).
    QPainterPath outlineStroke(int i) const;
    // The density colour bar (empty without an embedding or in points display).
    QRectF legendBar() const;
    // The labels as the next paint draws them: none intersects a handle, an outline stroke or
    // another label; a label that finds no free place is left out.
    QVector<Label> placedLabels() const;
    // The axes' names (a host with named embedding dimensions sets them); default
    // "embedding x" / "embedding y" (the embedding files carry no names the model keeps).
    void setAxisNames(const QString& x, const QString& y);
    QString axisNameX() const { return axisX_; }
    QString axisNameY() const { return axisY_; }
    // The largest voxel count of one density cell (the legend's top label); 0 before a paint.
    std::uint32_t densityMax() const { return densityMax_; }

    Tool tool() const { return tool_; }
    void setTool(Tool t);
    Display display() const { return display_; }
    void setDisplay(Display d);
    bool pointsAvailable() const;
    // Masked voxels (background, rendered as air) are left out of the embedding picture; on: grey.
    bool showMasked() const { return showMasked_; }
    void setShowMasked(bool on);
    bool hasMask() const { return !mask_.empty(); }
    ColorMap colorMap() const { return colorMap_; }
    void setColorMap(ColorMap m);

    int selectedRegion() const { return selected_; }
    void setSelectedRegion(int i);
    // The colour the next created region gets (alpha 50/255, as in the reference plugin): the
    // palette colour farthest from the existing regions' colours (RegionPalette.h).
    const Rgba& newRegionColor() const { return newColor_; }
    void setNewRegionColor(const Rgba& c) { newColor_ = c; }

    QString hoverText() const { return hoverText_; }
    RegionVoxelCounter& voxelCounter() { return counter_; }

signals:
    void selectionChanged(int region);
    void toolChanged(Tool tool);
    void hoverTextChanged(const QString& text);
    // What the canvas shows and whether points can be shown (new data may fall back to density).
    void displayChanged(TfCanvas::Display shown, bool pointsAvailable);

protected:
    bool event(QEvent* e) override;
    void paintEvent(QPaintEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void keyPressEvent(QKeyEvent* e) override;
    void leaveEvent(QEvent* e) override;
    void resizeEvent(QResizeEvent* e) override;

private:
    enum class Drag { None, CreateRect, CreateLasso, Move, Resize };
    struct Edges {
        bool left = false, right = false, top = false, bottom = false;
        bool any() const { return left || right || top || bottom; }
    };

    void onTfChanged();
    void onDataChanged();
    QRectF regionRect(const TfRegion& r) const; // widget-space bounds
    QPainterPath regionPath(const TfRegion& r) const; // the region's outline in widget space
    Edges edgesAt(const TfRegion& r, const QPointF& p) const;
    Qt::CursorShape cursorFor(const QPointF& p) const;
    // Candidates for a press, in the order they are checked: the selected region, then topmost first.
    QVector<int> hitOrder() const;
    void updateHover(const QPointF& p);
    void applyDrag(const QPointF& p);
    void finishCreate(const QPointF& p);
    void deleteRegion(int i);
    void pickNextColor();
    QFont labelFont() const;
    QRectF outerArea() const; // the widget minus the axis and legend strips
    const QImage& embeddingImage();
    const QImage& tfImage();

    SceneDocument* doc_;
    Tool tool_ = Tool::Rectangle;
    Display display_ = Display::Density;
    ColorMap colorMap_ = ColorMap::Viridis;
    std::vector<std::uint8_t> mask_;
    bool showMasked_ = false;
    int selected_ = -1;

    Drag drag_ = Drag::None;
    QPointF pressPos_, currentPos_;
    QVector<QPointF> lasso_;
    int dragIndex_ = -1;
    TfRegion dragStart_;
    Edges dragEdges_;

    Rgba newColor_;
    QRandomGenerator rng_{20240607u};
    QString hoverText_;
    QPointF hoverPos_;
    bool hoverValid_ = false;
    QString axisX_, axisY_;
    std::uint32_t densityMax_ = 0;
    RegionVoxelCounter counter_;

    QImage embeddingImage_;
    QSize embeddingImageSize_;
    bool embeddingImageValid_ = false;
    QImage tfImage_;
    bool tfImageValid_ = false;
};

} // namespace mvr::ui
