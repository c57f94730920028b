// The TF editor driven like a user (QTest mouse and key events on the canvas, control values on
// the side panel). Every check compares the document's TransferFunction with what the gesture must
// produce exactly, with normalised coordinates computed from the canvas's plot geometry.
#include "UiTestUtil.h"

#include "ui/ColorPicker.h"
#include "ui/MaterialMatrixWidget.h"
#include "ui/QtConvert.h"
#include "ui/SceneDocument.h"
#include "ui/EmbeddingImage.h"
#include "ui/TfCanvas.h"
#include "ui/TfEditorWidget.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QStandardItemModel>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMouseEvent>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QToolButton>
#include <QUndoStack>
#include <QTest>

#include <memory>

using namespace mvr;
using mvr::ui::ColorPicker;
using mvr::ui::SceneDocument;
using mvr::ui::TfCanvas;
using mvr::ui::TfEditorWidget;

namespace {

// The plot square as the widget lays it out: normalised (u, v) ↔ widget pixels, y up.
struct Plot {
    double left, top, side;
    explicit Plot(const QRectF& r) : left(r.left()), top(r.top()), side(r.width()) {}
    glm::dvec2 uv(QPoint p) const { return {(p.x() - left) / side, 1.0 - (p.y() - top) / side}; }
    QPoint px(double u, double v) const {
        return QPoint(int(std::lround(left + u * side)), int(std::lround(top + (1.0 - v) * side)));
    }
    QPoint px(const glm::dvec2& uv) const { return px(uv.x, uv.y); }
};

bool nearVec(const glm::dvec2& a, const glm::dvec2& b) { return uitest::near(a.x, b.x) && uitest::near(a.y, b.y); }

QString vecStr(const glm::dvec2& v) { return QStringLiteral("(%1, %2)").arg(v.x, 0, 'g', 17).arg(v.y, 0, 'g', 17); }

#define COMPARE_VEC(a, b) QVERIFY2(nearVec((a), (b)), qPrintable(vecStr(a) + " vs " + vecStr(b)))

} // namespace

class TfEditorTest : public QObject {
    Q_OBJECT
    std::unique_ptr<SceneDocument> doc;
    std::unique_ptr<TfEditorWidget> editor;
    TfCanvas* canvas = nullptr;

    const TransferFunction& tf() const { return doc->tf(); }
    Plot plot() const { return Plot(canvas->plotRect()); }

    void drag(QPoint from, const QList<QPoint>& via, QPoint to) {
        QTest::mousePress(canvas, Qt::LeftButton, {}, from);
        for (QPoint p : via) QTest::mouseMove(canvas, p);
        QTest::mouseRelease(canvas, Qt::LeftButton, {}, to);
    }
    // A rectangle from normalised a to b (drawn with the rectangle tool).
    void drawRect(glm::dvec2 a, glm::dvec2 b) {
        const Plot P = plot();
        drag(P.px(a), {P.px((a + b) * 0.5)}, P.px(b));
    }
    void hover(QPoint p) {
        QMouseEvent ev(QEvent::MouseMove, QPointF(p), canvas->mapToGlobal(QPointF(p)), Qt::NoButton, Qt::NoButton,
                       Qt::NoModifier);
        QApplication::sendEvent(canvas, &ev);
    }

private slots:
    void init() {
        doc = std::make_unique<SceneDocument>();
        Scene s = uitest::phantomScene(16);
        s.tf = TransferFunction(); // start from an empty TF
        doc->setScene(std::move(s));
        editor = std::make_unique<TfEditorWidget>(doc.get());
        editor->resize(480, 960);
        editor->show();
        QVERIFY(QTest::qWaitForWindowExposed(editor.get()));
        canvas = editor->canvas();
        QVERIFY(canvas->plotRect().width() > 200);
    }
    void cleanup() {
        editor.reset();
        doc.reset();
    }

    void drawRectangle() {
        const Plot P = plot();
        const Rgba colour = canvas->newRegionColor();
        const QPoint p0 = P.px(0.2, 0.7), p1 = P.px(0.3, 0.5), p2 = P.px(0.45, 0.3);
        drag(p0, {p1}, p2);
        QCOMPARE(tf().regionCount(), 1);
        const TfRegion& r = tf().region(0);
        QVERIFY(r.shape == RegionShape::Rectangle);
        COMPARE_VEC(r.rectMin, glm::dvec2(P.uv(p0).x, P.uv(p2).y));
        COMPARE_VEC(r.rectMax, glm::dvec2(P.uv(p2).x, P.uv(p0).y));
        QVERIFY(r.color == colour);
        QVERIFY(!r.gradient.enabled);
        QCOMPARE(tf().transitions().order(), 2);
        QCOMPARE(canvas->selectedRegion(), 0);
        QVERIFY(!(canvas->newRegionColor() == colour)); // the next region gets another colour
        // Dragged up-left instead of down-right: the same normalised rectangle.
        drag(p2 + QPoint(200, 0), {}, p0 + QPoint(200, 0));
        QCOMPARE(tf().regionCount(), 2);
        COMPARE_VEC(tf().region(1).rectMin, glm::dvec2(P.uv(p0 + QPoint(200, 0)).x, P.uv(p2).y));
        // A click without a drag creates nothing.
        QTest::mouseClick(canvas, Qt::LeftButton, {}, P.px(0.9, 0.95));
        QCOMPARE(tf().regionCount(), 2);
    }

    void drawLasso() {
        QTest::keyClick(canvas, Qt::Key_L);
        QVERIFY(canvas->tool() == TfCanvas::Tool::Lasso);
        QVERIFY(editor->lassoTool()->isChecked());
        const Plot P = plot();
        const QList<QPoint> pts{P.px(0.6, 0.2), P.px(0.8, 0.25), P.px(0.85, 0.45), P.px(0.7, 0.5), P.px(0.55, 0.4)};
        drag(pts[0], {pts[1], pts[2], pts[3]}, pts[4]);
        QCOMPARE(tf().regionCount(), 1);
        const TfRegion& r = tf().region(0);
        QVERIFY(r.shape == RegionShape::Polygon);
        QCOMPARE(int(r.polygon.size()), 5);
        for (int i = 0; i < 5; ++i) COMPARE_VEC(r.polygon[std::size_t(i)], P.uv(pts[i]));
        QTest::keyClick(canvas, Qt::Key_R);
        QVERIFY(canvas->tool() == TfCanvas::Tool::Rectangle);
    }

    void moveIsOneUndoStep() {
        drawRect({0.2, 0.3}, {0.5, 0.7});
        const TfRegion start = tf().region(0);
        const int steps = doc->undoStack()->count();
        const Plot P = plot();
        const QPoint press = P.px(0.35, 0.5);
        const QPoint end = press + QPoint(30, -20);
        drag(press, {press + QPoint(10, -5), press + QPoint(20, -12)}, end);
        const glm::dvec2 d = P.uv(end) - P.uv(press);
        COMPARE_VEC(tf().region(0).rectMin, start.rectMin + d);
        COMPARE_VEC(tf().region(0).rectMax, start.rectMax + d);
        QCOMPARE(doc->undoStack()->count(), steps + 1);
        QTest::keyClick(canvas, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(tf().region(0) == start);
    }

    void moveLasso() {
        canvas->setTool(TfCanvas::Tool::Lasso);
        const Plot P = plot();
        drag(P.px(0.2, 0.2), {P.px(0.6, 0.25), P.px(0.55, 0.7)}, P.px(0.25, 0.65));
        const TfRegion start = tf().region(0);
        const QPoint press = P.px(0.4, 0.45), end = press + QPoint(-25, 15);
        QVERIFY(start.contains(P.uv(press)));
        drag(press, {press + QPoint(-5, 5)}, end);
        const glm::dvec2 d = P.uv(end) - P.uv(press);
        for (std::size_t i = 0; i < start.polygon.size(); ++i) COMPARE_VEC(tf().region(0).polygon[i], start.polygon[i] + d);
    }

    void resizeByEdges() {
        drawRect({0.2, 0.3}, {0.5, 0.7});
        const TfRegion start = tf().region(0);
        const Plot P = plot();
        // Right edge, grabbed 4 px inside: only rectMax.x follows the mouse.
        const QPoint right = P.px(0.5, 0.5) + QPoint(-4, 0), rightEnd = right + QPoint(26, 0);
        drag(right, {right + QPoint(13, 0)}, rightEnd);
        TfRegion r = tf().region(0);
        COMPARE_VEC(r.rectMin, start.rectMin);
        COMPARE_VEC(r.rectMax, glm::dvec2(start.rectMax.x + (P.uv(rightEnd).x - P.uv(right).x), start.rectMax.y));
        // Top edge, grabbed 3 px outside, dragged up by 20 px.
        const TfRegion mid = r;
        const QPoint top = P.px(0.35, 0.7) + QPoint(0, -3), topEnd = top + QPoint(0, -20);
        drag(top, {}, topEnd);
        r = tf().region(0);
        COMPARE_VEC(r.rectMin, mid.rectMin);
        COMPARE_VEC(r.rectMax, glm::dvec2(mid.rectMax.x, mid.rectMax.y + (P.uv(topEnd).y - P.uv(top).y)));
        // Left edge dragged past the right edge: the rectangle flips (the old right edge stays).
        const TfRegion before = r;
        const QPoint left = P.px(before.rectMin) + QPoint(2, -40);
        const QPoint leftEnd = P.px(before.rectMax.x, 0.5) + QPoint(40, 0);
        drag(left, {}, QPoint(leftEnd.x(), left.y()));
        r = tf().region(0);
        const double movedLeft = before.rectMin.x + (P.uv(QPoint(leftEnd.x(), left.y())).x - P.uv(left).x);
        COMPARE_VEC(r.rectMin, glm::dvec2(before.rectMax.x, before.rectMin.y));
        COMPARE_VEC(r.rectMax, glm::dvec2(movedLeft, before.rectMax.y));
    }

    void resizeLassoStretchesIt() {
        canvas->setTool(TfCanvas::Tool::Lasso);
        const Plot P = plot();
        drag(P.px(0.2, 0.2), {P.px(0.6, 0.25), P.px(0.55, 0.7)}, P.px(0.25, 0.65));
        const TfRegion start = tf().region(0);
        const glm::dvec2 lo = start.boundsMin(), hi = start.boundsMax();
        const QPoint bottom = P.px((lo.x + hi.x) / 2, lo.y) + QPoint(0, 2), end = bottom + QPoint(0, 30);
        drag(bottom, {}, end);
        const double newLo = lo.y + (P.uv(end).y - P.uv(bottom).y);
        const TfRegion& r = tf().region(0);
        for (std::size_t i = 0; i < r.polygon.size(); ++i) {
            const glm::dvec2 v = start.polygon[i];
            const glm::dvec2 want(v.x, hi.y + (v.y - hi.y) * (newLo - hi.y) / (lo.y - hi.y));
            COMPARE_VEC(r.polygon[i], want);
        }
    }

    void deleteByHandleAndKey() {
        drawRect({0.1, 0.1}, {0.3, 0.3});
        drawRect({0.5, 0.5}, {0.8, 0.8});
        drawRect({0.1, 0.6}, {0.3, 0.9});
        const TransferFunction three = tf();
        // The handle of the middle region: the other two keep their geometry, the matrix shrinks.
        QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->deleteHandle(1).center().toPoint());
        QCOMPARE(tf().regionCount(), 2);
        QVERIFY(tf().region(0) == three.region(0));
        QVERIFY(tf().region(1) == three.region(2));
        QCOMPARE(tf().transitions().order(), 3);
        // Select the remaining second one by clicking inside, then the Delete key.
        const Plot P = plot();
        QTest::mouseClick(canvas, Qt::LeftButton, {}, P.px(0.2, 0.75));
        QCOMPARE(canvas->selectedRegion(), 1);
        QTest::keyClick(canvas, Qt::Key_Delete);
        QCOMPARE(tf().regionCount(), 1);
        QVERIFY(tf().region(0) == three.region(0));
        QCOMPARE(canvas->selectedRegion(), -1);
        // Undo twice restores the three regions exactly (matrix included).
        QTest::keyClick(canvas, Qt::Key_Z, Qt::ControlModifier);
        QTest::keyClick(canvas, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(tf() == three);
    }

    void matrixFollowsCreationAndDeletion() {
        mvr::ui::MaterialMatrixWidget matrix(doc.get());
        drawRect({0.1, 0.1}, {0.3, 0.3});
        drawRect({0.5, 0.5}, {0.8, 0.8});
        QCOMPARE(matrix.table()->rowCount(), 3);
        QCOMPARE(matrix.table()->columnCount(), 3);
        doc->editTf("cell", [](TransferFunction& t) { t.setTransition(2, 0, {1.f, 0.f, 0.f, 0.5f}); });
        QTest::mouseClick(canvas, Qt::LeftButton, {}, canvas->deleteHandle(0).center().toPoint());
        QCOMPARE(matrix.table()->rowCount(), 2);
        QCOMPARE(tf().transitions().at(1, 0), (Rgba{1.f, 0.f, 0.f, 0.5f})); // re-indexed, docs/decisions.md D5
        QCOMPARE(matrix.table()->verticalHeaderItem(1)->background().color(), ui::opaque(tf().region(0).color));
    }

    void recolour() {
        drawRect({0.2, 0.2}, {0.6, 0.6});
        ColorPicker* picker = editor->colorPicker();
        QVERIFY(picker->isEnabled());
        const Rgba original = tf().region(0).color;
        QCOMPARE(picker->color(), ui::toQColor(original)); // loaded from the selection
        const int s = picker->slider(ColorPicker::Saturation)->value();
        const int l = picker->slider(ColorPicker::Lightness)->value();
        const int a = picker->slider(ColorPicker::Alpha)->value();
        picker->slider(ColorPicker::Hue)->setValue(200);
        QVERIFY(tf().region(0).color == ui::toRgba(QColor::fromHsl(200, s, l, a)));
        picker->spinBox(ColorPicker::Alpha)->setValue(77);
        QVERIFY(tf().region(0).color == ui::toRgba(QColor::fromHsl(200, s, l, 77)));
        QCOMPARE(picker->slider(ColorPicker::Alpha)->value(), 77);
        // Consecutive picker edits are one step; undo restores the colour exactly.
        QTest::keyClick(canvas, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(tf().region(0).color == original);
        QCOMPARE(picker->color(), ui::toQColor(original));
    }

    void gradientControls() {
        drawRect({0.2, 0.2}, {0.6, 0.6});
        const QImage before = editor->gradientPreview()->pixmap().toImage();
        editor->gradientEnabled()->setChecked(true);
        editor->gradientType()->setCurrentIndex(1);
        editor->gradientSpin(TfEditorWidget::XOffset)->setValue(0.25);
        editor->gradientSpin(TfEditorWidget::Width)->setValue(2.0);
        editor->gradientRotation()->setValue(30);
        AlphaGradient want;
        want.enabled = true;
        want.type = GradientType::Radial;
        want.xOffset = 0.25;
        want.width = 2.0;
        want.rotationDeg = 30;
        QVERIFY(tf().region(0).gradient == want);
        QVERIFY(editor->gradientPreview()->pixmap().toImage() != before); // live preview
        // The exported TF follows: the centre keeps more alpha than a corner.
        const glm::dvec2 c = (tf().region(0).rectMin + tf().region(0).rectMax) * 0.5;
        QVERIFY(tf().regionAlphaAt(0, c) > tf().regionAlphaAt(0, tf().region(0).rectMin + glm::dvec2(1e-3)));
    }

    void globalAlpha() {
        drawRect({0.2, 0.2}, {0.6, 0.6});
        editor->globalAlphaEnabled()->setChecked(true);
        editor->globalAlphaValue()->setValue(200);
        QCOMPARE(tf().globalAlpha().enabled, true);
        QCOMPARE(tf().globalAlpha().value, 200.f / 255.f);
        QCOMPARE(tf().regionAlphaAt(0, {0.4, 0.4}), 200.f / 255.f);
    }

    void undoRedoRestoreExactly() {
        std::vector<TransferFunction> states{tf()};
        drawRect({0.2, 0.2}, {0.5, 0.5});
        states.push_back(tf());
        canvas->setTool(TfCanvas::Tool::Lasso);
        const Plot P = plot();
        drag(P.px(0.6, 0.6), {P.px(0.9, 0.62), P.px(0.85, 0.9)}, P.px(0.62, 0.88));
        states.push_back(tf());
        QTest::mouseClick(canvas, Qt::LeftButton, {}, P.px(0.35, 0.35)); // select the rectangle (no step)
        editor->colorPicker()->slider(ColorPicker::Hue)->setValue(10);
        states.push_back(tf());
        editor->gradientEnabled()->setChecked(true);
        states.push_back(tf());
        drag(P.px(0.35, 0.35), {}, P.px(0.35, 0.35) + QPoint(15, 15));
        states.push_back(tf());
        QTest::keyClick(canvas, Qt::Key_Delete);
        states.push_back(tf());
        QCOMPARE(doc->undoStack()->count(), int(states.size()) - 1);
        for (int i = int(states.size()) - 2; i >= 0; --i) {
            QTest::keyClick(canvas, Qt::Key_Z, Qt::ControlModifier);
            QVERIFY2(tf() == states[std::size_t(i)], qPrintable(QStringLiteral("undo to state %1").arg(i)));
        }
        for (std::size_t i = 1; i < states.size(); ++i) {
            QTest::keyClick(canvas, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
            QVERIFY2(tf() == states[i], qPrintable(QStringLiteral("redo to state %1").arg(i)));
        }
    }

    void hoverShowsCoordinatesAndVoxelCount() {
        // Nearly the whole plot: the phantom's centre cluster is its (masked) background, which
        // is not counted; the other clusters are.
        drawRect({0.02, 0.02}, {0.98, 0.98});
        const Plot P = plot();
        const QPoint p = P.px(0.5, 0.5);
        hover(p);
        const Scene& s = doc->scene();
        const EmbeddingBounds& b = s.embedding->bounds();
        const glm::dvec2 uv = P.uv(p);
        const QString x = QString::number(b.minX + uv.x * (b.maxX - b.minX), 'f', 3);
        const QString y = QString::number(b.minY + uv.y * (b.maxY - b.minY), 'f', 3);
        std::int64_t n = 0;
        for (std::int64_t i = 0; i < s.embedding->size(); ++i)
            if (!s.volume->masked(i) && tf().region(0).contains(s.embedding->normalized(i))) ++n;
        QVERIFY(n > 0);
        QVERIFY(n < s.embedding->size());
        const QString text = canvas->hoverText();
        QVERIFY2(text.contains(QStringLiteral("x %1, y %2").arg(x, y)), qPrintable(text));
        QVERIFY2(text.contains(QStringLiteral("%1 voxels").arg(n)), qPrintable(text));
        QCOMPARE(editor->hoverLabel()->text(), text);
        // Cached per geometry: hovering again does not recount.
        hover(p + QPoint(1, 0));
        QCOMPARE(canvas->voxelCounter().cachedGeometries(), 1);
    }

    void densityAndPointsDisplay() {
        // The phantom 16³ has 4096 points: both displays are offered and paint.
        QVERIFY(canvas->pointsAvailable());
        const QImage density = canvas->grab().toImage();
        canvas->setDisplay(TfCanvas::Display::Points);
        const QImage points = canvas->grab().toImage();
        QVERIFY(density != points);
        // y up: the densest cluster (phantom background, layout (0,0), centre) is dark-ish in the
        // middle; the top-left corner of the plot is empty (white).
        const QRectF r = canvas->plotRect();
        QCOMPARE(density.pixelColor(QPoint(int(r.left()) + 2, int(r.top()) + 2)), QColor(Qt::white));
    }

    void displayBoxShowsWhatTheCanvasShows() {
        // Points on a small embedding, then one too large for points (the canvas falls back to
        // density), then the small one again: the box follows, offers Points only where it can
        // be drawn, and picking Points works again (it used to stay on "Points" over a density).
        auto pointsItem = [&] {
            return qobject_cast<QStandardItemModel*>(editor->displayBox()->model())->item(1);
        };
        editor->displayBox()->setCurrentIndex(1);
        QCOMPARE(canvas->display(), TfCanvas::Display::Points);
        QVERIFY(pointsItem()->isEnabled());
        Scene big = uitest::phantomScene(28); // 21 952 points > kMaxPointsDisplay
        QVERIFY(big.embedding->size() > ui::kMaxPointsDisplay);
        Scene small = doc->scene();
        doc->setScene(std::move(big));
        QCOMPARE(canvas->display(), TfCanvas::Display::Density);
        QCOMPARE(editor->displayBox()->currentIndex(), 0);
        QVERIFY(!pointsItem()->isEnabled());
        doc->setScene(std::move(small));
        QVERIFY(pointsItem()->isEnabled());
        QCOMPARE(editor->displayBox()->currentIndex(), 0);
        editor->displayBox()->setCurrentIndex(1);
        QCOMPARE(canvas->display(), TfCanvas::Display::Points);
    }

    // Masked voxels (the phantom's background) are left out of the density by default; the
    // "Masked" box shows them grey. A masked point far (2 cells) from every unmasked one marks a
    // cell with masked points only; an unmasked point far from every masked one the opposite.
    void maskedVoxelsLeftOutOfTheDensity() {
        const Scene& s = doc->scene();
        QVERIFY(s.volume->hasMask() && s.volume->maskedCount() > 0);
        const std::vector<float> uv = s.embedding->normalizedAll();
        const std::vector<std::uint8_t>& mask = s.volume->mask();
        const int side = 256, grid = side / 2;
        const double far = 2.5 / grid;
        auto isolated = [&](bool masked) {
            for (std::size_t i = 0; i < mask.size(); ++i) {
                if ((mask[i] != 0) != masked) continue;
                bool alone = true;
                for (std::size_t j = 0; j < mask.size() && alone; ++j)
                    if ((mask[j] != 0) != masked && std::abs(uv[2 * i] - uv[2 * j]) < far &&
                        std::abs(uv[2 * i + 1] - uv[2 * j + 1]) < far)
                        alone = false;
                if (alone) return int(i);
            }
            return -1;
        };
        const int air = isolated(true), data = isolated(false);
        QVERIFY2(air >= 0 && data >= 0, "no isolated masked / unmasked point in the phantom's embedding");
        auto at = [&](const QImage& img, int i) {
            return img.pixelColor(std::clamp(int(uv[2 * std::size_t(i)] * side), 0, side - 1),
                                  std::clamp(int((1.0f - uv[2 * std::size_t(i) + 1]) * side), 0, side - 1));
        };
        const QImage all = ui::densityImage(*s.embedding, side, ui::ColorMap::Viridis); // no mask: as before
        const QImage hidden = ui::densityImage(*s.embedding, side, ui::ColorMap::Viridis, mask);
        const QImage grey = ui::densityImage(*s.embedding, side, ui::ColorMap::Viridis, mask, ui::MaskedDisplay::Grey);
        QCOMPARE(at(all, air).alpha(), 255);    // without the mask the background is density
        QCOMPARE(at(hidden, air).alpha(), 0);   // left out
        const QColor g = at(grey, air);
        QCOMPARE(g.alpha(), 255);
        QVERIFY(g.red() == g.green() && g.green() == g.blue() && g.red() >= 150);
        QCOMPARE(at(hidden, data), at(grey, data)); // data cells are the same either way
        QVERIFY(at(hidden, data).alpha() == 255 && at(hidden, data) != QColor(g));
        // The canvas: the box is enabled (a mask exists), off by default; on, the cell turns grey.
        QVERIFY(editor->showMaskedBox()->isEnabled());
        QVERIFY(!editor->showMaskedBox()->isChecked() && !canvas->showMasked());
        const Plot P = plot();
        const QPoint p = P.px(double(uv[2 * std::size_t(air)]), double(uv[2 * std::size_t(air) + 1]));
        const QColor before = canvas->grab().toImage().pixelColor(p);
        editor->showMaskedBox()->setChecked(true);
        QVERIFY(canvas->showMasked());
        const QColor after = canvas->grab().toImage().pixelColor(p);
        QVERIFY2(after.red() == after.green() && after.green() == after.blue() && after.red() >= 150,
                 qPrintable(QStringLiteral("masked cell on the canvas: %1").arg(after.name())));
        QVERIFY(before != after);
    }
};

MVR_UI_TEST(TfEditorTest);
#include "TfEditorTest.moc"
