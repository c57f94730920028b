// The embedding view of the TF editor: the density legend and axis labels (pixels of a grab and
// the placed label rectangles), labels clear of handles and outlines, the region list (rename,
// hide, solo, reorder, voxel counts against the classification oracle), no stale hover text or
// region panel, and distinct colours for new regions. Offscreen platform, no GL.
#include "UiTestUtil.h"

#include "core/TfTextures.h"
#include "render/oracle/ClassificationOracle.h"
#include "ui/ColorPicker.h"
#include "ui/EmbeddingImage.h"
#include "ui/QtConvert.h"
#include "ui/RegionListWidget.h"
#include "ui/RegionPalette.h"
#include "ui/SceneDocument.h"
#include "ui/TfCanvas.h"
#include "ui/TfEditorWidget.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>

#include <algorithm>
#include <memory>

using namespace mvr;
using mvr::ui::RegionListWidget;
using mvr::ui::SceneDocument;
using mvr::ui::TfCanvas;
using mvr::ui::TfEditorWidget;

namespace {

TfRegion rect(glm::dvec2 lo, glm::dvec2 hi, Rgba c, std::string name = {}) {
    TfRegion r;
    r.name = std::move(name);
    r.rectMin = lo;
    r.rectMax = hi;
    r.color = c;
    return r;
}

// Three overlapping rectangles over the phantom's embedding.
TransferFunction overlapping() {
    TransferFunction tf;
    tf.addRegion(rect({0.0, 0.0}, {0.7, 0.7}, {1.f, 0.f, 0.f, 0.4f}, "low"));
    tf.addRegion(rect({0.3, 0.3}, {1.0, 1.0}, {0.f, 0.8f, 0.f, 0.4f}, "high"));
    tf.addRegion(rect({0.4, 0.0}, {0.6, 1.0}, {0.f, 0.f, 1.f, 0.4f}, "band"));
    return tf;
}

// Per region, the unmasked voxels the oracle's materialAt gives it (hidden regions skipped there too).
std::vector<std::int64_t> oracleCounts(const Scene& s) {
    const oracle::TfOracle o(s.tf);
    std::vector<std::int64_t> n(std::size_t(s.tf.regionCount()), 0);
    for (std::int64_t i = 0; i < s.embedding->size(); ++i) {
        if (s.volume->masked(i)) continue;
        const int m = o.materialAt(s.embedding->normalized(i));
        if (m > 0) ++n[std::size_t(m - 1)];
    }
    return n;
}

int colourDistance(const QColor& a, const QColor& b) {
    return std::max({std::abs(a.red() - b.red()), std::abs(a.green() - b.green()), std::abs(a.blue() - b.blue())});
}

} // namespace

class EmbeddingViewTest : public QObject {
    Q_OBJECT
    std::unique_ptr<SceneDocument> doc;
    std::unique_ptr<TfEditorWidget> editor;
    TfCanvas* canvas = nullptr;
    RegionListWidget* list = nullptr;

    void open(TransferFunction tf) {
        Scene s = uitest::phantomScene(16);
        s.tf = std::move(tf);
        doc->setScene(std::move(s));
    }
    QPoint px(double u, double v) const { return canvas->toWidget({u, v}).toPoint(); }
    void hover(QPoint p) {
        QMouseEvent ev(QEvent::MouseMove, QPointF(p), canvas->mapToGlobal(QPointF(p)), Qt::NoButton, Qt::NoButton,
                       Qt::NoModifier);
        QApplication::sendEvent(canvas, &ev);
    }
    void checkCountsAgainstOracle() {
        list->refreshCounts();
        const std::vector<std::int64_t> want = oracleCounts(doc->scene());
        QCOMPARE(list->table()->rowCount(), int(want.size()));
        for (int i = 0; i < int(want.size()); ++i)
            QVERIFY2(list->shownCount(i) == want[std::size_t(i)],
                     qPrintable(QStringLiteral("region %1: list %2, oracle %3").arg(i + 1).arg(list->shownCount(i)).arg(want[std::size_t(i)])));
    }

private slots:
    void init() {
        doc = std::make_unique<SceneDocument>();
        Scene s = uitest::phantomScene(16);
        s.tf = TransferFunction();
        doc->setScene(std::move(s));
        editor = std::make_unique<TfEditorWidget>(doc.get());
        editor->resize(480, 1100);
        editor->show();
        QVERIFY(QTest::qWaitForWindowExposed(editor.get()));
        canvas = editor->canvas();
        list = editor->regionList();
        QVERIFY(canvas->plotRect().width() > 200);
    }
    void cleanup() {
        editor.reset();
        doc.reset();
    }

    void legendShowsTheDensityScale() {
        const QImage img = canvas->grab().toImage();
        const QRectF bar = canvas->legendBar(), plot = canvas->plotRect();
        QVERIFY(!bar.isEmpty());
        QVERIFY(!bar.intersects(plot)); // it covers no data
        // The largest count of one density cell, counted here: about 2 px cells as densityImage bins.
        const Scene& s = doc->scene();
        const int grid = std::max(16, int(plot.width()) / 2);
        std::vector<std::uint32_t> bins(std::size_t(grid * grid), 0);
        for (std::int64_t i = 0; i < s.embedding->size(); ++i) {
            if (s.volume->masked(i)) continue;
            const glm::vec2 uv(s.embedding->normalized(i));
            const int gx = std::clamp(int(uv.x * float(grid)), 0, grid - 1), gy = std::clamp(int((1.f - uv.y) * float(grid)), 0, grid - 1);
            ++bins[std::size_t(gy * grid + gx)];
        }
        const std::uint32_t maxCount = *std::max_element(bins.begin(), bins.end());
        QVERIFY(maxCount > 1);
        QCOMPARE(canvas->densityMax(), maxCount);
        // The bar: the colour map from one voxel per bin (bottom) to the largest count (top).
        const int x = int(bar.center().x());
        const QColor top = img.pixelColor(x, int(bar.top()) + 1), bottom = img.pixelColor(x, int(bar.bottom()) - 2);
        const QColor wantTop = ui::colorMapAt(ui::ColorMap::Viridis, 1.0);
        const QColor wantBottom = ui::colorMapAt(ui::ColorMap::Viridis, ui::densityLevel(1, maxCount));
        QVERIFY2(colourDistance(top, wantTop) <= 8, qPrintable(top.name() + " vs " + wantTop.name()));
        QVERIFY2(colourDistance(bottom, wantBottom) <= 8, qPrintable(bottom.name() + " vs " + wantBottom.name()));
        // Its scale: 1 and the largest count labelled, outside the plot.
        QStringList texts;
        for (const TfCanvas::Label& l : canvas->placedLabels())
            if (l.kind == TfCanvas::Label::Legend) {
                texts << l.text;
                QVERIFY(!l.rect.intersects(plot));
            }
        QVERIFY2(texts.contains(QString::number(maxCount)), qPrintable(texts.join('|')));
        QVERIFY2(texts.contains(QStringLiteral("1")), qPrintable(texts.join('|')));
        // Magma: the bar follows the chosen map.
        canvas->setColorMap(ui::ColorMap::Magma);
        const QColor magmaTop = canvas->grab().toImage().pixelColor(x, int(bar.top()) + 1);
        QVERIFY(colourDistance(magmaTop, ui::colorMapAt(ui::ColorMap::Magma, 1.0)) <= 8);
        // Points display: no density, no legend.
        canvas->setDisplay(TfCanvas::Display::Points);
        QVERIFY(canvas->legendBar().isEmpty());
    }

    void axisLabelsNameTheAxes() {
        auto texts = [&](TfCanvas::Label::Kind kind) {
            QStringList t;
            for (const TfCanvas::Label& l : canvas->placedLabels())
                if (l.kind == kind) {
                    t << l.text;
                    if (l.rect.intersects(canvas->plotRect())) t << QStringLiteral("<covers the plot>");
                }
            return t;
        };
        QCOMPARE(texts(TfCanvas::Label::AxisName), (QStringList{"embedding x", "embedding y"}));
        const EmbeddingBounds& b = doc->scene().embedding->bounds();
        QCOMPARE(texts(TfCanvas::Label::AxisRange),
                 (QStringList{QString::number(b.minX, 'g', 4), QString::number(b.maxX, 'g', 4),
                              QString::number(b.minY, 'g', 4), QString::number(b.maxY, 'g', 4)}));
        canvas->setAxisNames(QStringLiteral("tSNE 1"), QStringLiteral("tSNE 2"));
        QCOMPARE(texts(TfCanvas::Label::AxisName), (QStringList{"tSNE 1", "tSNE 2"}));
    }

    void labelsAvoidHandlesAndOutlines() {
        // Regions in the corners where the range labels used to be drawn (inside the plot, at its
        // bottom-left and top-right corners), and two named ones side by side.
        TransferFunction tf;
        tf.addRegion(rect({0.0, 0.0}, {0.3, 0.12}, {1.f, 0.f, 0.f, 0.3f}, "corner low"));
        tf.addRegion(rect({0.62, 0.9}, {1.0, 1.0}, {0.f, 0.f, 1.f, 0.3f}, "corner high"));
        tf.addRegion(rect({0.3, 0.4}, {0.45, 0.6}, {0.f, 0.6f, 0.f, 0.3f}, "a rather long region name"));
        tf.addRegion(rect({0.46, 0.4}, {0.6, 0.6}, {0.6f, 0.f, 0.6f, 0.3f}, "next"));
        open(tf);
        canvas->setSelectedRegion(1);
        const QVector<TfCanvas::Label> labels = canvas->placedLabels();
        // Where the old code drew its corner labels: this case overlapped a handle or an outline.
        const QRectF plot = canvas->plotRect();
        const QRectF oldLow(plot.left() + 3, plot.bottom() - 16, plot.width() / 2, 14);
        const QRectF oldHigh(plot.center().x(), plot.top() + 2, plot.width() / 2 - 3, 14);
        auto blocked = [&](const QRectF& r) {
            for (int i = 0; i < doc->tf().regionCount(); ++i)
                if (canvas->deleteHandle(i).intersects(r) || canvas->outlineStroke(i).intersects(r)) return true;
            return false;
        };
        QVERIFY(blocked(oldLow));
        QVERIFY(blocked(oldHigh));
        int axis = 0, names = 0;
        for (int a = 0; a < labels.size(); ++a) {
            const TfCanvas::Label& l = labels[a];
            QVERIFY2(!blocked(l.rect), qPrintable(l.text));
            for (int b = a + 1; b < labels.size(); ++b)
                QVERIFY2(!l.rect.intersects(labels[b].rect), qPrintable(l.text + " / " + labels[b].text));
            QVERIFY(canvas->rect().contains(l.rect.toAlignedRect()));
            axis += l.kind == TfCanvas::Label::AxisRange || l.kind == TfCanvas::Label::AxisName;
            names += l.kind == TfCanvas::Label::RegionName;
        }
        QCOMPARE(axis, 6);  // every axis label found a place
        QCOMPARE(names, 4); // and every region's name
    }

    void regionListEditsTheTf() {
        open(overlapping());
        QCOMPARE(list->table()->rowCount(), 3);
        QCOMPARE(list->table()->item(1, RegionListWidget::NameColumn)->text(), QStringLiteral("high"));
        checkCountsAgainstOracle();
        // Rename (the name cell edited), one undo step.
        list->table()->item(0, RegionListWidget::NameColumn)->setText(QStringLiteral("renamed"));
        QCOMPARE(doc->tf().region(0).name, std::string("renamed"));
        doc->undoStack()->undo();
        QCOMPARE(doc->tf().region(0).name, std::string("low"));
        QCOMPARE(list->table()->item(0, RegionListWidget::NameColumn)->text(), QStringLiteral("low"));
        // Hide: the region classifies nothing; the rendered tables lose it.
        const MaterialIdImage idsBefore = rasterizeMaterialIds(doc->tf(), 64);
        list->table()->item(1, RegionListWidget::HideColumn)->setCheckState(Qt::Checked);
        QVERIFY(doc->tf().region(1).hidden);
        QVERIFY(rasterizeMaterialIds(doc->tf(), 64).texels != idsBefore.texels);
        const MaterialIdImage idsHidden = rasterizeMaterialIds(doc->tf(), 64);
        QVERIFY(std::none_of(idsHidden.texels.begin(), idsHidden.texels.end(), [](std::uint8_t m) { return m == 2; }));
        checkCountsAgainstOracle();
        QCOMPARE(list->shownCount(1), std::int64_t(0));
        // Solo: only that region shown; solo again shows all.
        list->table()->item(2, RegionListWidget::SoloColumn)->setCheckState(Qt::Checked);
        QVERIFY(doc->tf().region(0).hidden && doc->tf().region(1).hidden && !doc->tf().region(2).hidden);
        QVERIFY(list->isSolo(2));
        QCOMPARE(list->table()->item(2, RegionListWidget::SoloColumn)->checkState(), Qt::Checked);
        checkCountsAgainstOracle();
        list->table()->item(2, RegionListWidget::SoloColumn)->setCheckState(Qt::Unchecked);
        for (int i = 0; i < 3; ++i) QVERIFY(!doc->tf().region(i).hidden);
        checkCountsAgainstOracle();
        // Reorder: "band" (on top) one row up; the overlap of band and high now goes to high.
        const glm::dvec2 overlap(0.5, 0.8);
        QCOMPARE(doc->tf().materialAt(overlap), 3);
        canvas->setSelectedRegion(2);
        QVERIFY(list->upButton()->isEnabled());
        QVERIFY(!list->downButton()->isEnabled());
        list->upButton()->click();
        QCOMPARE(doc->tf().region(1).name, std::string("band"));
        QCOMPARE(doc->tf().region(2).name, std::string("high"));
        QCOMPARE(canvas->selectedRegion(), 1); // the selection follows the moved region
        QCOMPARE(list->table()->item(1, RegionListWidget::NameColumn)->text(), QStringLiteral("band"));
        QCOMPARE(oracle::TfOracle(doc->tf()).materialAt(overlap), 3);
        QCOMPARE(doc->tf().region(doc->tf().materialAt(overlap) - 1).name, std::string("high"));
        checkCountsAgainstOracle();
        doc->undoStack()->undo();
        QVERIFY(doc->tf() == overlapping());
    }

    void countsAreComputedOncePerChange() {
        open(overlapping());
        list->refreshCounts();
        const int n = canvas->voxelCounter().classifications();
        for (int k = 0; k < 3; ++k) {
            canvas->repaint();
            list->repaint();
            list->refreshCounts();
        }
        QCOMPARE(canvas->voxelCounter().classifications(), n); // not per paint
        list->rename(0, QStringLiteral("x"));                  // no change of what is classified
        list->refreshCounts();
        QCOMPARE(canvas->voxelCounter().classifications(), n);
        list->setHidden(0, true);
        list->refreshCounts();
        QCOMPARE(canvas->voxelCounter().classifications(), n + 1);
        // Without a forced refresh the list recounts by itself after the delay.
        list->setHidden(0, false);
        QTRY_COMPARE(canvas->voxelCounter().classifications(), n + 2);
        checkCountsAgainstOracle();
    }

    void hoverForgetsADeletedRegion() {
        TransferFunction tf;
        tf.addRegion(rect({0.05, 0.05}, {0.3, 0.3}, {1.f, 0.f, 0.f, 0.3f}, "first"));
        tf.addRegion(rect({0.6, 0.6}, {0.9, 0.9}, {0.f, 0.f, 1.f, 0.3f}, "second"));
        open(tf);
        const QPoint onSecond = px(0.75, 0.75);
        hover(onSecond);
        QVERIFY2(canvas->hoverText().contains(QStringLiteral("“second”")), qPrintable(canvas->hoverText()));
        // Deleted with the Delete key while the cursor stays on it.
        canvas->setSelectedRegion(1);
        canvas->setFocus();
        QTest::keyClick(canvas, Qt::Key_Delete);
        QCOMPARE(doc->tf().regionCount(), 1);
        QVERIFY2(!canvas->hoverText().contains(QStringLiteral("region")), qPrintable(canvas->hoverText()));
        QVERIFY2(!editor->hoverLabel()->text().contains(QStringLiteral("second")), qPrintable(editor->hoverLabel()->text()));
        // Undo brings it back under the cursor, and the read-out says so.
        doc->undoStack()->undo();
        QVERIFY2(canvas->hoverText().contains(QStringLiteral("region 2 “second”")), qPrintable(canvas->hoverText()));
        // Deleting the first region renumbers the second: the read-out follows.
        doc->editTf(QStringLiteral("delete"), [](TransferFunction& t) { t.removeRegion(0); });
        QVERIFY2(canvas->hoverText().contains(QStringLiteral("region 1 “second”")), qPrintable(canvas->hoverText()));
        // The cursor leaves, then the region is deleted from the panel: the label names nothing gone.
        QEvent leave(QEvent::Leave);
        QApplication::sendEvent(canvas, &leave);
        canvas->setSelectedRegion(0);
        for (QPushButton* b : editor->findChildren<QPushButton*>())
            if (b->text() == QStringLiteral("Delete")) b->click();
        QCOMPARE(doc->tf().regionCount(), 0);
        QVERIFY2(!editor->hoverLabel()->text().contains(QStringLiteral("second")), qPrintable(editor->hoverLabel()->text()));
        QCOMPARE(editor->hoverLabel()->text(), TfEditorWidget::hoverHint());
    }

    void regionPanelShowsTheNewScene() {
        TransferFunction a;
        TfRegion r = rect({0.2, 0.2}, {0.5, 0.5}, {0.9f, 0.1f, 0.1f, 0.7f}, "from scene A");
        r.gradient.enabled = true;
        r.gradient.xOffset = 0.5;
        r.gradient.width = 3.0;
        r.gradient.rotationDeg = 30;
        a.addRegion(r);
        open(a);
        canvas->setSelectedRegion(0);
        QCOMPARE(editor->gradientSpin(TfEditorWidget::XOffset)->value(), 0.5);
        QVERIFY(editor->gradientEnabled()->isChecked());
        // Another scene: its regions in the list, nothing of scene A in the (disabled) panel.
        Scene b = uitest::phantomScene(16);
        const TransferFunction btf = b.tf;
        doc->setScene(std::move(b));
        QCOMPARE(canvas->selectedRegion(), -1);
        const AlphaGradient none;
        QCOMPARE(editor->gradientSpin(TfEditorWidget::XOffset)->value(), none.xOffset);
        QCOMPARE(editor->gradientSpin(TfEditorWidget::Width)->value(), none.width);
        QCOMPARE(editor->gradientRotation()->value(), int(none.rotationDeg));
        QVERIFY(!editor->gradientEnabled()->isChecked());
        QVERIFY(!editor->gradientEnabled()->isEnabled());
        QVERIFY(editor->colorPicker()->color() != ui::toQColor(r.color));
        QCOMPARE(editor->regionLabel()->text(), QStringLiteral("No region selected"));
        QCOMPARE(list->table()->rowCount(), btf.regionCount());
        for (int i = 0; i < btf.regionCount(); ++i)
            QCOMPARE(list->table()->item(i, RegionListWidget::NameColumn)->text(), ui::qstr(btf.region(i).name));
        checkCountsAgainstOracle();
    }

    void newRegionColoursStayApart() {
        // Eight regions drawn one after another: each new colour keeps its distance from all before.
        for (int k = 0; k < 8; ++k) {
            const Rgba next = canvas->newRegionColor();
            for (const TfRegion& r : doc->tf().regions())
                QVERIFY2(ui::deltaE(next, r.color) >= TfCanvas::kMinColorDistance,
                         qPrintable(QStringLiteral("region %1: ΔE %2").arg(k + 1).arg(ui::deltaE(next, r.color))));
            const double u = 0.05 + 0.11 * k;
            QTest::mousePress(canvas, Qt::LeftButton, {}, px(u, 0.2));
            QTest::mouseMove(canvas, px(u + 0.05, 0.3));
            QTest::mouseRelease(canvas, Qt::LeftButton, {}, px(u + 0.08, 0.4));
            QCOMPARE(doc->tf().regionCount(), k + 1);
            QVERIFY(doc->tf().region(k).color == next);
        }
        // A scene whose region has (nearly) the colour that was next: the next one is picked again.
        const Rgba next = canvas->newRegionColor();
        TransferFunction tf;
        tf.addRegion(rect({0.1, 0.1}, {0.2, 0.2}, {next.r, next.g, next.b * 0.98f, 0.5f}));
        open(tf);
        QVERIFY(ui::deltaE(canvas->newRegionColor(), tf.region(0).color) >= TfCanvas::kMinColorDistance);
    }
};

MVR_UI_TEST(EmbeddingViewTest);
#include "EmbeddingViewTest.moc"
