#pragma once
// The TF editor's region list: one row per region in the TF's order (row i = region i, material
// i + 1; later rows are drawn on top and win where regions overlap): its colour swatch and name
// (editable: rename), the voxels it classifies (RegionVoxelCounter::classifiedCounts, refreshed
// once after a TF or data change, not per paint), Hide (TfRegion::hidden: the region classifies
// nothing) and Solo (shows only this region; again: shows all), and Up / Down buttons that move
// the current row (TransferFunction::moveRegion). Every change is one undoable SceneDocument edit;
// the current row follows the canvas's selected region and selects it.
#include <QWidget>

#include <cstdint>

class QTableWidget;
class QTableWidgetItem;
class QTimer;
class QToolButton;

namespace mvr::ui {

class SceneDocument;
class TfCanvas;

class RegionListWidget : public QWidget {
    Q_OBJECT
public:
    enum Column { NameColumn, VoxelsColumn, HideColumn, SoloColumn, ColumnCount };
    // Delay that merges the count refreshes of one drag (ms).
    static constexpr int kCountDelayMs = 120;

    RegionListWidget(SceneDocument* doc, TfCanvas* canvas, QWidget* parent = nullptr);

    QTableWidget* table() const { return table_; }
    QToolButton* upButton() const { return up_; }
    QToolButton* downButton() const { return down_; }

    // The actions behind the controls (each one undo step).
    void rename(int i, const QString& name);
    void setHidden(int i, bool hidden);
    // Hides every other region and shows i; when i already is the only one shown, shows all.
    void solo(int i);
    bool isSolo(int i) const;
    void move(int i, int delta);
    // Recounts now (otherwise kCountDelayMs after the last change); the count column's values.
    void refreshCounts();
    std::int64_t shownCount(int i) const;

private:
    void rebuild();
    void onItemChanged(QTableWidgetItem* item);
    void updateButtons();

    SceneDocument* doc_;
    TfCanvas* canvas_;
    QTableWidget* table_ = nullptr;
    QToolButton* up_ = nullptr;
    QToolButton* down_ = nullptr;
    QTimer* countTimer_ = nullptr;
    bool updating_ = false;
};

} // namespace mvr::ui
