// The material-transition matrix editor: layout, header colours, selecting a cell with the mouse
// and editing its colour and alpha, and following region creation / deletion.
#include "UiTestUtil.h"

#include "ui/ColorPicker.h"
#include "ui/MaterialMatrixWidget.h"
#include "ui/QtConvert.h"
#include "ui/SceneDocument.h"

#include <QHeaderView>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>

#include <memory>
#include <utility>

using namespace mvr;
using mvr::ui::ColorPicker;
using mvr::ui::MaterialMatrixWidget;
using mvr::ui::SceneDocument;

class MaterialMatrixTest : public QObject {
    Q_OBJECT
    std::unique_ptr<SceneDocument> doc;
    std::unique_ptr<MaterialMatrixWidget> matrix;

    void clickCell(int row, int column) {
        QTableWidget* t = matrix->table();
        const QRect r = t->visualItemRect(t->item(row, column));
        QTest::mouseClick(t->viewport(), Qt::LeftButton, {}, r.center());
    }

private slots:
    void init() {
        doc = std::make_unique<SceneDocument>();
        doc->setScene(uitest::phantomScene(12)); // 5 regions
        matrix = std::make_unique<MaterialMatrixWidget>(doc.get());
        matrix->resize(360, 480);
        matrix->show();
        QVERIFY(QTest::qWaitForWindowExposed(matrix.get()));
    }
    void cleanup() {
        matrix.reset();
        doc.reset();
    }

    void layoutAndHeaders() {
        const TransferFunction& tf = doc->tf();
        QTableWidget* t = matrix->table();
        QCOMPARE(t->rowCount(), tf.regionCount() + 1);
        QCOMPARE(t->columnCount(), tf.regionCount() + 1);
        QCOMPARE(t->verticalHeaderItem(0)->text(), QStringLiteral("air"));
        QCOMPARE(t->horizontalHeaderItem(3)->text(), QStringLiteral("3"));
        for (int k = 1; k <= tf.regionCount(); ++k) {
            QCOMPARE(t->horizontalHeaderItem(k)->background().color(), ui::opaque(tf.region(k - 1).color));
            QCOMPARE(t->verticalHeaderItem(k)->background().color(), ui::opaque(tf.region(k - 1).color));
        }
        QCOMPARE(matrix->selectedFrom(), 0); // default air → air
        QCOMPARE(matrix->selectedTo(), 0);
    }

    void selectAndEditCell() {
        const TransferFunction before = doc->tf();
        clickCell(1, 2);
        QCOMPARE(matrix->selectedFrom(), 1);
        QCOMPARE(matrix->selectedTo(), 2);
        ColorPicker* picker = matrix->colorPicker();
        QCOMPARE(picker->color(), ui::toQColor(before.transitions().at(1, 2)));
        const int h = picker->slider(ColorPicker::Hue)->value(), s = picker->slider(ColorPicker::Saturation)->value(),
                  l = picker->slider(ColorPicker::Lightness)->value();
        picker->spinBox(ColorPicker::Alpha)->setValue(33);
        const Rgba want = ui::toRgba(QColor::fromHsl(h, s, l, 33));
        QVERIFY(doc->tf().transitions().at(1, 2) == want);
        // Nothing else changed.
        TransferFunction expected = before;
        expected.setTransition(1, 2, want);
        QVERIFY(doc->tf() == expected);
        // Another cell: the diagonal (interior of material 3).
        clickCell(3, 3);
        picker->slider(ColorPicker::Hue)->setValue(120);
        QCOMPARE(doc->tf().transitions().at(3, 3),
                 ui::toRgba(QColor::fromHsl(120, picker->slider(ColorPicker::Saturation)->value(),
                                            picker->slider(ColorPicker::Lightness)->value(),
                                            picker->slider(ColorPicker::Alpha)->value())));
        doc->undoStack()->undo();
        doc->undoStack()->undo();
        QVERIFY(doc->tf() == before);
    }

    void followsRegions() {
        QTableWidget* t = matrix->table();
        const int n = doc->tf().regionCount();
        doc->editTf("add", [](TransferFunction& tf) {
            TfRegion r;
            r.rectMin = {0.1, 0.1};
            r.rectMax = {0.2, 0.2};
            r.color = {0.f, 1.f, 0.f, 0.5f};
            tf.addRegion(r);
        });
        QCOMPARE(t->rowCount(), n + 2);
        QCOMPARE(t->horizontalHeaderItem(n + 1)->background().color(), QColor(0, 255, 0));
        const Rgba kept = doc->tf().transitions().at(3, 4);
        clickCell(3, 4);
        doc->editTf("remove", [](TransferFunction& tf) { tf.removeRegion(0); });
        QCOMPARE(t->rowCount(), n + 1);
        // Rows and columns shifted down by one (docs/decisions.md D5): old 3 → 4 is now 2 → 3.
        QCOMPARE(doc->tf().transitions().at(2, 3), kept);
        QCOMPARE(t->item(2, 3)->data(Qt::UserRole + 1).value<QColor>(), ui::toQColor(kept));
        // Removing everything leaves the 1×1 air table and a valid selection.
        doc->editTf("clear", [](TransferFunction& tf) {
            while (tf.regionCount() > 0) tf.removeRegion(0);
        });
        QCOMPARE(t->rowCount(), 1);
        QCOMPARE(matrix->selectedFrom(), 0);
        QCOMPARE(matrix->selectedTo(), 0);
    }

    // Regions and materials linked: a new region's row and column are visible in its colour; a
    // region colour change recolours the cells not set by hand; custom cells carry the corner mark
    // (checked on the painted table) and "Follow region colour" links them again.
    void cellsFollowRegionColoursUnlessCustom() {
        QTableWidget* t = matrix->table();
        const int m = doc->tf().regionCount() + 1;
        doc->editTf("add", [](TransferFunction& tf) {
            TfRegion r;
            r.rectMin = {0.1, 0.1};
            r.rectMax = {0.2, 0.2};
            r.color = {0.f, 1.f, 0.f, 0.5f};
            tf.linkNewRegionCells(tf.addRegion(r)); // as the canvas does for a drawn region
        });
        for (const auto& [f, to] : {std::pair{0, m}, {m, m}, {1, m}}) {
            const QColor c = t->item(f, to)->data(Qt::UserRole + 1).value<QColor>();
            QVERIFY2(c.alpha() > 0, "a new region's cell is transparent");
            QCOMPARE(QColor(c.red(), c.green(), c.blue()), QColor(0, 255, 0));
            QVERIFY(!t->item(f, to)->data(MaterialMatrixWidget::kCustomRole).toBool());
        }
        // A cell set by hand: hue of (1 → m) moved through the picker.
        clickCell(1, m);
        QVERIFY(!matrix->followButton()->isEnabled());
        matrix->colorPicker()->slider(ColorPicker::Hue)->setValue(240);
        doc->endMerge();
        QVERIFY(doc->tf().transitionIsCustom(1, m));
        QVERIFY(t->item(1, m)->data(MaterialMatrixWidget::kCustomRole).toBool());
        QVERIFY(matrix->followButton()->isEnabled());
        const Rgba custom = doc->tf().transitions().at(1, m);
        // The region's colour changes: linked cells follow, the custom one stays.
        doc->editTf("recolour", [m](TransferFunction& tf) { tf.setRegionColor(m - 1, {1.f, 0.f, 0.f, 0.5f}); });
        const QColor surface = t->item(0, m)->data(Qt::UserRole + 1).value<QColor>();
        QCOMPARE(QColor(surface.red(), surface.green(), surface.blue()), QColor(255, 0, 0));
        QVERIFY(doc->tf().transitions().at(1, m) == custom);
        // Painted: the custom cell's top-right corner is the dark mark, a linked cell's is not.
        QCoreApplication::processEvents();
        const QImage img = t->viewport()->grab().toImage();
        auto corner = [&](int f, int to) {
            const QRect r = t->visualItemRect(t->item(f, to));
            return img.pixelColor(r.right() - 3, r.top() + 3);
        };
        QVERIFY2(corner(1, m).lightness() < 60, "no custom mark on the cell set by hand");
        QVERIFY2(corner(0, m).lightness() > 60, "a linked cell carries the custom mark");
        // Follow region colour: the cell takes the region's rgb and keeps its alpha.
        matrix->followButton()->click();
        const Rgba linked = doc->tf().transitions().at(1, m);
        QVERIFY(!doc->tf().transitionIsCustom(1, m));
        QCOMPARE(linked.r, 1.f);
        QCOMPARE(linked.g, 0.f);
        QCOMPARE(linked.a, custom.a);
        QVERIFY(!t->item(1, m)->data(MaterialMatrixWidget::kCustomRole).toBool());
        QVERIFY(!matrix->followButton()->isEnabled());
    }
};

MVR_UI_TEST(MaterialMatrixTest);
#include "MaterialMatrixTest.moc"
