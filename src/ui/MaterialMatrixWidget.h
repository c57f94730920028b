#pragma once
// The material-transition matrix of the two-step TF (docs/decisions.md K4): an (M+1)² table,
// row = from material, column = to material, index 0 = air; headers coloured with the region
// colours; diagonal cells (interior colours) marked. Selecting a cell loads its colour into the
// picker; editing the picker writes that cell. The table follows region creation and deletion
// (the model re-indexes rows and columns, docs/decisions.md D5). Cells follow their region's colour
// unless set by hand (TransferFunction's linked cells); custom cells carry a corner mark.
#include "core/Color.h"
#include "core/Revision.h"

#include <vector>

#include <QPoint>
#include <QWidget>

class QLabel;
class QPushButton;
class QTableWidget;

namespace mvr::ui {

class ColorPicker;
class SceneDocument;

class MaterialMatrixWidget : public QWidget {
    Q_OBJECT
public:
    static constexpr int kCellSize = 22;
    // Item data: true on cells whose colour was set by hand (TransferFunction::transitionIsCustom).
    static constexpr int kCustomRole = Qt::UserRole + 2;

    explicit MaterialMatrixWidget(SceneDocument* doc, QWidget* parent = nullptr);

    QTableWidget* table() const { return table_; }
    ColorPicker* colorPicker() const { return picker_; }
    // Makes the selected custom cell follow its region again (disabled for linked cells).
    QPushButton* followButton() const { return followButton_; }
    // (from, to) of the selected cell; (0, 0) = air → air by default.
    int selectedFrom() const { return from_; }
    int selectedTo() const { return to_; }
    void selectCell(int from, int to);

private:
    void rebuild();
    void refreshPicker();

    SceneDocument* doc_;
    QTableWidget* table_ = nullptr;
    QLabel* cellLabel_ = nullptr;
    ColorPicker* picker_ = nullptr;
    int from_ = 0, to_ = 0;
    bool updating_ = false;
    bool cellsValid_ = false;
    Revision cellsRevision_ = 0;
    std::vector<Rgba> cellColors_;
    QPushButton* followButton_ = nullptr;
};

} // namespace mvr::ui
