#include "ui/TfCanvas.h"

#include "ui/QtConvert.h"
#include "ui/RegionPalette.h"
#include "ui/SceneDocument.h"

#include <QFontMetricsF>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPainterPathStroker>

#include <algorithm>
#include <cmath>
#include <utility>

namespace mvr::ui {

namespace {

// One undo step per drag gesture (SceneDocument merges consecutive edits with this key).
constexpr int kDragMergeKey = 1;
constexpr double kLassoMinStepPx = 2.0;
// The TF preview is rasterised at no more than this many texels per side and scaled up.
constexpr int kTfPreviewMax = 256;

glm::dvec2 clamp01(const glm::dvec2& v) { return {std::clamp(v.x, 0.0, 1.0), std::clamp(v.y, 0.0, 1.0)}; }

double distance(const QPointF& a, const QPointF& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

// A count in at most five characters (the legend's column is that wide): 12345, 123k, 1.23M.
QString compactCount(std::uint32_t n) {
    if (n < 100000) return QString::number(n);
    if (n < 1000000) return QString::number(n / 1000) + QLatin1Char('k');
    return QString::number(double(n) / 1e6, 'f', n < 10000000 ? 2 : 1) + QLatin1Char('M');
}

constexpr double kLabelGap = 3.0;     // px between a label and what it labels
constexpr double kStrokeWidth = 7.0;  // px: an outline and the selection frame around it
constexpr int kMaxNamedRegions = 64;  // more regions: only the list names them

} // namespace

TfCanvas::TfCanvas(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(160, 160);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    setAttribute(Qt::WA_OpaquePaintEvent);
    pickNextColor();
    connect(doc_, &SceneDocument::tfChanged, this, &TfCanvas::onTfChanged);
    connect(doc_, &SceneDocument::dataChanged, this, &TfCanvas::onDataChanged);
    onDataChanged();
}

QFont TfCanvas::labelFont() const {
    QFont f = font();
    f.setPointSizeF(std::max(6.0, f.pointSizeF() * 0.8));
    return f;
}

QRectF TfCanvas::outerArea() const {
    const QFontMetricsF fm(labelFont());
    const double text = std::ceil(fm.height());
    const double left = text + 2.0, bottom = text + 2.0;
    const double right = kLegendBar + kLabelGap + std::ceil(std::max(fm.horizontalAdvance(QStringLiteral("00000")), text)) + 2.0;
    return {left, 0.0, std::max(1.0, width() - left - right), std::max(1.0, height() - bottom)};
}

QRectF TfCanvas::plotRect() const {
    // Whole pixels, so widget positions map to normalised coordinates without half-pixel offsets.
    const QRectF a = outerArea();
    const double side = std::max(1.0, std::floor(std::min(a.width(), a.height()) - 2.0 * kMargin));
    const double left = a.left() + std::floor((a.width() - side) / 2.0), top = a.top() + std::floor((a.height() - side) / 2.0);
    return {left, top, side, side};
}

QRectF TfCanvas::legendBar() const {
    if (!doc_->scene().embedding || display_ != Display::Density) return {};
    const QRectF plot = plotRect();
    return {plot.right() + kMargin, plot.top(), kLegendBar, plot.height()};
}

void TfCanvas::setAxisNames(const QString& x, const QString& y) {
    if (x == axisX_ && y == axisY_) return;
    axisX_ = x;
    axisY_ = y;
    update();
}

QPainterPath TfCanvas::regionPath(const TfRegion& r) const {
    QPainterPath path;
    if (r.shape == RegionShape::Rectangle) {
        path.addRect(regionRect(r));
    } else {
        QPolygonF poly;
        for (const glm::dvec2& v : r.polygon) poly << toWidget(v);
        path.addPolygon(poly);
        path.closeSubpath();
    }
    return path;
}

QPainterPath TfCanvas::outlineStroke(int i) const {
    const QPainterPath path = regionPath(doc_->tf().region(i));
    QPainterPathStroker stroker;
    stroker.setWidth(kStrokeWidth);
    return stroker.createStroke(path);
}

QVector<TfCanvas::Label> TfCanvas::placedLabels() const {
    QVector<Label> out;
    const Scene& scene = doc_->scene();
    if (!scene.embedding) return out;
    const QFontMetricsF fm(labelFont());
    const double th = std::ceil(fm.height());
    const QRectF plot = plotRect(), bounds = rect();
    const TransferFunction& tf = doc_->tf();
    // What labels must not cover: every delete handle and outline stroke.
    QVector<QRectF> handles;
    QVector<QPainterPath> strokes;
    QVector<QRectF> strokeBounds;
    for (int i = 0; i < tf.regionCount(); ++i) {
        handles << deleteHandle(i).adjusted(-2, -2, 2, 2);
        strokes << outlineStroke(i);
        strokeBounds << strokes.back().boundingRect();
    }
    auto free = [&](const QRectF& r) {
        if (!bounds.contains(r)) return false;
        for (const QRectF& h : handles)
            if (h.intersects(r)) return false;
        for (qsizetype k = 0; k < strokes.size(); ++k)
            if (strokeBounds[k].intersects(r) && strokes[k].intersects(r)) return false;
        for (const Label& l : out)
            if (l.rect.intersects(r)) return false;
        return true;
    };
    // The first free candidate is taken; none free: the label is left out.
    auto place = [&](Label::Kind kind, const QString& text, const QVector<QRectF>& candidates, int region = -1,
                     bool vertical = false) {
        for (const QRectF& c : candidates)
            if (free(c)) {
                out.push_back({kind, text, c, region, vertical});
                return;
            }
    };
    auto width = [&fm](const QString& t) { return std::ceil(fm.horizontalAdvance(t)) + 2.0; };

    // Axes: ranges at the plot's ends and the names in the middle, outside the handle margin.
    const EmbeddingBounds& b = scene.embedding->bounds();
    const QString xName = axisX_.isEmpty() ? tr("embedding x") : axisX_;
    const QString yName = axisY_.isEmpty() ? tr("embedding y") : axisY_;
    const QString x0 = QString::number(b.minX, 'g', 4), x1 = QString::number(b.maxX, 'g', 4);
    const QString y0 = QString::number(b.minY, 'g', 4), y1 = QString::number(b.maxY, 'g', 4);
    const double below = plot.bottom() + kMargin, left = plot.left() - kMargin - th;
    place(Label::AxisRange, x0, {QRectF(plot.left(), below, width(x0), th)});
    place(Label::AxisRange, x1, {QRectF(plot.right() - width(x1), below, width(x1), th)});
    place(Label::AxisName, xName, {QRectF(plot.center().x() - width(xName) / 2, below, width(xName), th)});
    place(Label::AxisRange, y0, {QRectF(left, plot.bottom() - width(y0), th, width(y0))}, -1, true);
    place(Label::AxisRange, y1, {QRectF(left, plot.top(), th, width(y1))}, -1, true);
    place(Label::AxisName, yName, {QRectF(left, plot.center().y() - width(yName) / 2, th, width(yName))}, -1, true);

    // Legend: the largest count at the bar's top, 1 at its bottom, the scale's name between.
    const QRectF bar = legendBar();
    if (!bar.isEmpty()) {
        const double x = bar.right() + kLabelGap;
        const QString top = compactCount(densityMax_), caption = tr("voxels / bin (log)");
        place(Label::Legend, top, {QRectF(x, bar.top(), width(top), th)});
        place(Label::Legend, QStringLiteral("1"), {QRectF(x, bar.bottom() - th, width(QStringLiteral("1")), th)});
        if (width(caption) < bar.height() - 2.0 * th - 4.0)
            place(Label::Legend, caption, {QRectF(x, bar.center().y() - width(caption) / 2, th, width(caption))}, -1, true);
    }

    // Region numbers and names: inside the top-left corner, else below, above or right of the shape.
    if (tf.regionCount() <= kMaxNamedRegions)
        for (int i = 0; i < tf.regionCount(); ++i) {
            const TfRegion& r = tf.region(i);
            QString text = QString::number(i + 1);
            if (!r.name.empty()) text += QLatin1Char(' ') + fm.elidedText(qstr(r.name), Qt::ElideRight, 160);
            const double w = width(text);
            const QRectF rr = regionRect(r);
            const double g = kStrokeWidth / 2 + 1;
            place(Label::RegionName, text,
                  {QRectF(rr.left() + g, rr.top() + g, w, th), QRectF(rr.left(), rr.bottom() + g, w, th),
                   QRectF(rr.left(), rr.top() - g - th, w, th), QRectF(rr.right() + g, rr.bottom() - th, w, th),
                   QRectF(rr.left() - g - w, rr.top(), w, th)},
                  i);
        }
    return out;
}

QPointF TfCanvas::toWidget(const glm::dvec2& uv) const {
    const QRectF r = plotRect();
    return {r.left() + uv.x * r.width(), r.top() + (1.0 - uv.y) * r.height()};
}

glm::dvec2 TfCanvas::toNormalized(const QPointF& p) const {
    const QRectF r = plotRect();
    return {(p.x() - r.left()) / r.width(), 1.0 - (p.y() - r.top()) / r.height()};
}

QRectF TfCanvas::regionRect(const TfRegion& r) const {
    return QRectF(toWidget({r.boundsMin().x, r.boundsMax().y}), toWidget({r.boundsMax().x, r.boundsMin().y}));
}

QRectF TfCanvas::deleteHandle(int i) const {
    const QRectF r = regionRect(doc_->tf().region(i));
    return {r.right(), r.top() - kHandleSize, kHandleSize, kHandleSize};
}

void TfCanvas::setTool(Tool t) {
    if (t == tool_) return;
    tool_ = t;
    if (drag_ == Drag::CreateRect || drag_ == Drag::CreateLasso) drag_ = Drag::None;
    emit toolChanged(t);
    update();
}

bool TfCanvas::pointsAvailable() const {
    const auto& e = doc_->scene().embedding;
    return e && e->size() <= kMaxPointsDisplay;
}

void TfCanvas::setDisplay(Display d) {
    if (d == Display::Points && !pointsAvailable()) d = Display::Density;
    if (d == display_) return;
    display_ = d;
    embeddingImageValid_ = false;
    update();
    emit displayChanged(display_, pointsAvailable());
}

void TfCanvas::setColorMap(ColorMap m) {
    if (m == colorMap_) return;
    colorMap_ = m;
    embeddingImageValid_ = false;
    update();
}

void TfCanvas::setSelectedRegion(int i) {
    if (i < -1 || i >= doc_->tf().regionCount()) i = -1;
    if (i == selected_) return;
    selected_ = i;
    emit selectionChanged(i);
    update();
}

void TfCanvas::pickNextColor() {
    std::vector<Rgba> existing;
    for (const TfRegion& r : doc_->tf().regions()) existing.push_back(r.color);
    newColor_ = distinctRegionColor(existing, rng_.generate());
}

void TfCanvas::onTfChanged() {
    tfImageValid_ = false;
    if (selected_ >= doc_->tf().regionCount()) setSelectedRegion(-1);
    // A loaded, recoloured or undone TF may now hold the next colour (or one close to it).
    for (const TfRegion& r : doc_->tf().regions())
        if (deltaE(r.color, newColor_) < kMinColorDistance) {
            pickNextColor();
            break;
        }
    // The read-out names regions by position: re-read it for the TF as it is now (not while a
    // drag edits the TF at every move: the release re-reads it once).
    if (hoverValid_ && drag_ == Drag::None) updateHover(hoverPos_);
    update();
}

void TfCanvas::onDataChanged() {
    const Scene& s = doc_->scene();
    std::vector<std::uint8_t> mask;
    if (s.volume && s.embedding && s.volume->hasMask() && s.volume->voxelCount() == s.embedding->size())
        mask = s.volume->mask();
    mask_ = mask;
    counter_.setData(s.embedding, std::move(mask));
    embeddingImageValid_ = tfImageValid_ = false;
    drag_ = Drag::None;
    selected_ = -1;
    hoverValid_ = false;
    if (!hoverText_.isEmpty()) {
        hoverText_.clear();
        emit hoverTextChanged(hoverText_);
    }
    emit selectionChanged(-1);
    if (!pointsAvailable()) display_ = Display::Density;
    update();
    emit displayChanged(display_, pointsAvailable());
}

void TfCanvas::setShowMasked(bool on) {
    if (showMasked_ == on) return;
    showMasked_ = on;
    embeddingImageValid_ = false;
    update();
}

void TfCanvas::resizeEvent(QResizeEvent* e) {
    embeddingImageValid_ = tfImageValid_ = false;
    QWidget::resizeEvent(e);
}

const QImage& TfCanvas::embeddingImage() {
    const int side = int(plotRect().width());
    if (!embeddingImageValid_ || embeddingImageSize_ != QSize(side, side)) {
        const auto& e = doc_->scene().embedding;
        if (!e)
            embeddingImage_ = QImage();
        else if (display_ == Display::Points && pointsAvailable())
            embeddingImage_ = pointsImage(*e, side, mask_, showMasked_ ? MaskedDisplay::Grey : MaskedDisplay::Hidden);
        else
            embeddingImage_ = densityImage(*e, side, colorMap_, mask_, showMasked_ ? MaskedDisplay::Grey : MaskedDisplay::Hidden,
                                           &densityMax_);
        embeddingImageSize_ = QSize(side, side);
        embeddingImageValid_ = true;
    }
    return embeddingImage_;
}

const QImage& TfCanvas::tfImage() {
    if (tfImageValid_) return tfImage_;
    const TransferFunction& tf = doc_->tf();
    const int res = std::max(1, std::min(kTfPreviewMax, int(plotRect().width())));
    tfImage_ = QImage(res, res, QImage::Format_ARGB32_Premultiplied);
    tfImage_.fill(Qt::transparent);
    if (tf.regionCount() > 0) {
        glm::dvec2 lo(1.0), hi(0.0);
        for (const TfRegion& r : tf.regions()) {
            lo = glm::min(lo, r.boundsMin());
            hi = glm::max(hi, r.boundsMax());
        }
        const int x0 = std::clamp(int(std::floor(lo.x * res)), 0, res), x1 = std::clamp(int(std::ceil(hi.x * res)), 0, res);
        const int y0 = std::clamp(int(std::floor((1.0 - hi.y) * res)), 0, res),
                  y1 = std::clamp(int(std::ceil((1.0 - lo.y) * res)), 0, res);
        for (int y = y0; y < y1; ++y) {
            auto* row = reinterpret_cast<QRgb*>(tfImage_.scanLine(y));
            const double v = 1.0 - (y + 0.5) / res;
            for (int x = x0; x < x1; ++x) {
                const Rgba c = tf.colorAt({(x + 0.5) / res, v});
                if (c.a <= 0.f) continue;
                auto q = [&c](float ch) { return int(std::lround(std::clamp(ch * c.a, 0.f, 1.f) * 255.f)); };
                row[x] = qRgba(q(c.r), q(c.g), q(c.b), int(std::lround(std::clamp(c.a, 0.f, 1.f) * 255.f)));
            }
        }
    }
    tfImageValid_ = true;
    return tfImage_;
}

void TfCanvas::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), palette().window());
    const QRectF plot = plotRect();
    p.fillRect(plot, Qt::white);
    const Scene& scene = doc_->scene();
    if (!scene.embedding) {
        p.setPen(QColor(120, 120, 120));
        p.drawText(plot, Qt::AlignCenter, tr("No embedding loaded"));
        return;
    }
    p.drawImage(plot.topLeft(), embeddingImage());
    {
        p.save();
        p.setRenderHint(QPainter::SmoothPixmapTransform);
        p.drawImage(plot, tfImage());
        p.restore();
    }
    p.setPen(QPen(QColor(150, 150, 150), 1));
    p.setBrush(Qt::NoBrush);
    p.drawRect(plot.adjusted(-0.5, -0.5, 0.5, 0.5));

    // The density legend: the colour map from the level of one voxel per bin up to the largest count.
    if (const QRectF bar = legendBar(); !bar.isEmpty()) {
        const double lo = densityLevel(1, std::max<std::uint32_t>(densityMax_, 1));
        const int h = int(bar.height());
        for (int y = 0; y < h; ++y) {
            const double t = h > 1 ? lo + (1.0 - lo) * (1.0 - double(y) / double(h - 1)) : 1.0;
            p.fillRect(QRectF(bar.left(), bar.top() + y, bar.width(), 1.0), colorMapAt(colorMap_, t));
        }
        p.setPen(QPen(QColor(150, 150, 150), 1));
        p.drawRect(bar.adjusted(-0.5, -0.5, 0.5, 0.5));
    }

    p.setRenderHint(QPainter::Antialiasing);
    const TransferFunction& tf = doc_->tf();
    for (int i = 0; i < tf.regionCount(); ++i) {
        const TfRegion& r = tf.region(i);
        const QPainterPath path = regionPath(r);
        const bool sel = i == selected_;
        if (sel) {
            p.setPen(QPen(Qt::white, 5));
            p.drawPath(path);
        }
        // A hidden region (it classifies nothing) keeps a dashed outline, so it can be found again.
        p.setPen(QPen(opaque(r.color), 2, r.hidden ? Qt::DashLine : Qt::SolidLine));
        p.drawPath(path);
        if (sel) {
            p.setPen(QPen(Qt::black, 1, Qt::DashLine));
            p.drawRect(regionRect(r).adjusted(-3, -3, 3, 3));
        }
        const QRectF h = deleteHandle(i);
        p.setPen(QPen(QColor(70, 70, 70), 1));
        p.setBrush(Qt::white);
        p.drawRect(h);
        p.setPen(QPen(sel ? QColor(200, 30, 30) : QColor(70, 70, 70), 1.5));
        p.drawLine(h.topLeft() + QPointF(2.5, 2.5), h.bottomRight() - QPointF(2.5, 2.5));
        p.drawLine(h.topRight() + QPointF(-2.5, 2.5), h.bottomLeft() + QPointF(2.5, -2.5));
        p.setBrush(Qt::NoBrush);
    }

    // Labels last, where placedLabels() found room for them.
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setFont(labelFont());
    for (const Label& l : placedLabels()) {
        if (l.kind == Label::RegionName) {
            p.fillRect(l.rect, QColor(255, 255, 255, 190));
            p.setPen(QColor(30, 30, 30));
        } else {
            p.setPen(l.kind == Label::AxisName ? QColor(60, 60, 60) : QColor(110, 110, 110));
        }
        if (l.vertical) {
            p.save();
            p.translate(l.rect.left(), l.rect.bottom());
            p.rotate(-90);
            p.drawText(QRectF(0, 0, l.rect.height(), l.rect.width()), Qt::AlignCenter, l.text);
            p.restore();
        } else {
            p.drawText(l.rect, Qt::AlignCenter, l.text);
        }
    }

    if (drag_ == Drag::CreateRect) {
        p.setPen(QPen(opaque(newColor_), 1.5, Qt::DashLine));
        p.setBrush(toQColor(newColor_));
        p.drawRect(QRectF(pressPos_, currentPos_).normalized());
    } else if (drag_ == Drag::CreateLasso && lasso_.size() > 1) {
        p.setPen(QPen(opaque(newColor_), 1.5, Qt::DashLine));
        p.setBrush(toQColor(newColor_));
        p.drawPolygon(QPolygonF(lasso_));
    }
}

TfCanvas::Edges TfCanvas::edgesAt(const TfRegion& r, const QPointF& p) const {
    const QRectF rr = regionRect(r);
    // Small regions keep a movable middle: the tolerance shrinks to a quarter of the side.
    const double tolX = std::min(kEdgeTolerance, std::max(3.0, rr.width() / 4.0));
    const double tolY = std::min(kEdgeTolerance, std::max(3.0, rr.height() / 4.0));
    Edges e;
    const bool inV = p.y() >= rr.top() - tolY && p.y() <= rr.bottom() + tolY;
    const bool inH = p.x() >= rr.left() - tolX && p.x() <= rr.right() + tolX;
    const double dl = std::abs(p.x() - rr.left()), dr = std::abs(p.x() - rr.right());
    const double dt = std::abs(p.y() - rr.top()), db = std::abs(p.y() - rr.bottom());
    if (inV && inH) {
        if (dl <= tolX && dl <= dr) e.left = true;
        else if (dr <= tolX) e.right = true;
        if (dt <= tolY && dt <= db) e.top = true;
        else if (db <= tolY) e.bottom = true;
    }
    return e;
}

QVector<int> TfCanvas::hitOrder() const {
    QVector<int> order;
    const int n = doc_->tf().regionCount();
    if (selected_ >= 0 && selected_ < n) order << selected_;
    for (int i = n - 1; i >= 0; --i)
        if (i != selected_) order << i;
    return order;
}

Qt::CursorShape TfCanvas::cursorFor(const QPointF& p) const {
    const TransferFunction& tf = doc_->tf();
    for (int i : hitOrder()) {
        if (deleteHandle(i).adjusted(-2, -2, 2, 2).contains(p)) return Qt::PointingHandCursor;
        const Edges e = edgesAt(tf.region(i), p);
        if ((e.left && e.top) || (e.right && e.bottom)) return Qt::SizeFDiagCursor;
        if ((e.right && e.top) || (e.left && e.bottom)) return Qt::SizeBDiagCursor;
        if (e.left || e.right) return Qt::SizeHorCursor;
        if (e.top || e.bottom) return Qt::SizeVerCursor;
    }
    for (int i = tf.regionCount() - 1; i >= 0; --i)
        if (tf.region(i).contains(toNormalized(p))) return Qt::SizeAllCursor;
    return Qt::CrossCursor;
}

void TfCanvas::mousePressEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton || !doc_->hasData()) return;
    setFocus(Qt::MouseFocusReason);
    const QPointF p = e->position();
    const TransferFunction& tf = doc_->tf();
    doc_->endMerge();
    pressPos_ = currentPos_ = p;
    // Pass 1: handles and edges (the selected region first, then from the top of the stack).
    for (int i : hitOrder()) {
        if (deleteHandle(i).adjusted(-2, -2, 2, 2).contains(p)) {
            deleteRegion(i);
            return;
        }
        const Edges edges = edgesAt(tf.region(i), p);
        if (edges.any()) {
            drag_ = Drag::Resize;
            dragIndex_ = i;
            dragStart_ = tf.region(i);
            dragEdges_ = edges;
            setSelectedRegion(i);
            return;
        }
    }
    // Pass 2: inside a shape, topmost first (what is drawn on top is what the click hits).
    const glm::dvec2 uv = toNormalized(p);
    for (int i = tf.regionCount() - 1; i >= 0; --i)
        if (tf.region(i).contains(uv)) {
            drag_ = Drag::Move;
            dragIndex_ = i;
            dragStart_ = tf.region(i);
            setSelectedRegion(i);
            return;
        }
    setSelectedRegion(-1);
    if (tool_ == Tool::Rectangle) {
        drag_ = Drag::CreateRect;
    } else {
        drag_ = Drag::CreateLasso;
        lasso_ = {p};
    }
    update();
}

void TfCanvas::mouseMoveEvent(QMouseEvent* e) {
    const QPointF p = e->position();
    if (drag_ == Drag::None) {
        updateHover(p);
        if (doc_->hasData()) setCursor(cursorFor(p));
        return;
    }
    currentPos_ = p;
    if (drag_ == Drag::CreateLasso) {
        if (distance(lasso_.back(), p) >= kLassoMinStepPx) lasso_ << p;
        update();
    } else if (drag_ == Drag::CreateRect) {
        update();
    } else {
        applyDrag(p);
    }
}

void TfCanvas::mouseReleaseEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton || drag_ == Drag::None) return;
    const QPointF p = e->position();
    if (drag_ == Drag::Move || drag_ == Drag::Resize) {
        applyDrag(p);
        drag_ = Drag::None;
    } else {
        finishCreate(p);
    }
    doc_->endMerge();
    updateHover(p);
    update();
}

void TfCanvas::applyDrag(const QPointF& p) {
    if (dragIndex_ < 0 || dragIndex_ >= doc_->tf().regionCount()) return;
    const glm::dvec2 d = toNormalized(p) - toNormalized(pressPos_);
    TfRegion r = dragStart_;
    if (drag_ == Drag::Move) {
        r.rectMin += d;
        r.rectMax += d;
        for (glm::dvec2& v : r.polygon) v += d;
    } else {
        const glm::dvec2 lo = dragStart_.boundsMin(), hi = dragStart_.boundsMax();
        // Per axis: the grabbed edge follows the mouse, the opposite one stays; passing it flips
        // the shape (the grabbed side becomes the other side), as the reference plugin did
        // (docs/decisions.md K2).
        auto axis = [&](bool lowEdge, bool highEdge, double loV, double hiV, double delta, double& fixed,
                        double& moving, double& movingOld) {
            if (lowEdge) {
                fixed = hiV;
                movingOld = loV;
                moving = loV + delta;
            } else if (highEdge) {
                fixed = loV;
                movingOld = hiV;
                moving = hiV + delta;
            } else {
                return false;
            }
            return true;
        };
        double fx = 0, mx = 0, mxOld = 0, fy = 0, my = 0, myOld = 0;
        const bool ax = axis(dragEdges_.left, dragEdges_.right, lo.x, hi.x, d.x, fx, mx, mxOld);
        const bool ay = axis(dragEdges_.bottom, dragEdges_.top, lo.y, hi.y, d.y, fy, my, myOld);
        if ((ax && mx == fx) || (ay && my == fy)) return; // zero size: the model would refuse it
        if (r.shape == RegionShape::Rectangle) {
            if (ax) {
                r.rectMin.x = std::min(fx, mx);
                r.rectMax.x = std::max(fx, mx);
            }
            if (ay) {
                r.rectMin.y = std::min(fy, my);
                r.rectMax.y = std::max(fy, my);
            }
        } else {
            // The lasso is stretched with its bounding box.
            for (glm::dvec2& v : r.polygon) {
                if (ax) v.x = fx + (v.x - fx) * (mx - fx) / (mxOld - fx);
                if (ay) v.y = fy + (v.y - fy) * (my - fy) / (myOld - fy);
            }
        }
    }
    const int index = dragIndex_;
    doc_->editTf(drag_ == Drag::Move ? tr("Move region") : tr("Resize region"),
                 [&](TransferFunction& tf) { tf.setRegion(index, r); }, kDragMergeKey);
}

void TfCanvas::finishCreate(const QPointF& p) {
    const Drag kind = drag_;
    drag_ = Drag::None;
    TfRegion r;
    r.color = newColor_;
    if (kind == Drag::CreateRect) {
        if (std::abs(p.x() - pressPos_.x()) < kMinDragPx || std::abs(p.y() - pressPos_.y()) < kMinDragPx) return;
        const glm::dvec2 a = clamp01(toNormalized(pressPos_)), b = clamp01(toNormalized(p));
        r.shape = RegionShape::Rectangle;
        r.rectMin = glm::min(a, b);
        r.rectMax = glm::max(a, b);
    } else {
        if (distance(lasso_.back(), p) >= kLassoMinStepPx) lasso_ << p;
        const QVector<QPointF> path = std::exchange(lasso_, {});
        if (path.size() < 3) return;
        r.shape = RegionShape::Polygon;
        for (const QPointF& q : path) r.polygon.push_back(clamp01(toNormalized(q)));
    }
    int created = -1;
    const bool ok = doc_->editTf(kind == Drag::CreateRect ? tr("Add rectangle") : tr("Add lasso"),
                                 [&](TransferFunction& tf) {
                                     created = tf.addRegion(r);
                                     tf.linkNewRegionCells(created); // visible in the material modes
                                 });
    if (!ok) return; // e.g. a lasso without area, or the 255-region limit
    pickNextColor();
    setSelectedRegion(created);
}

void TfCanvas::deleteRegion(int i) {
    if (i < 0 || i >= doc_->tf().regionCount()) return;
    doc_->editTf(tr("Delete region"), [i](TransferFunction& tf) { tf.removeRegion(i); });
    drag_ = Drag::None;
    if (selected_ == i) {
        setSelectedRegion(-1);
    } else if (selected_ > i) {
        selected_ = selected_ - 1;
        emit selectionChanged(selected_);
    }
    update();
}

bool TfCanvas::event(QEvent* e) {
    // Claim the editor's keys before window-wide shortcuts (Edit ▸ Undo, …) see them, so the
    // behaviour is the same inside mvr-studio and inside another host.
    if (e->type() == QEvent::ShortcutOverride) {
        auto* k = static_cast<QKeyEvent*>(e);
        const Qt::KeyboardModifiers mods = k->modifiers() & (Qt::ControlModifier | Qt::ShiftModifier | Qt::AltModifier);
        const int key = k->key();
        const bool plain = mods == Qt::NoModifier;
        const bool ctrl = mods & Qt::ControlModifier;
        if ((plain && (key == Qt::Key_Delete || key == Qt::Key_Backspace || key == Qt::Key_Escape || key == Qt::Key_R ||
                       key == Qt::Key_L)) ||
            (ctrl && (key == Qt::Key_Z || key == Qt::Key_Y))) {
            e->accept();
            return true;
        }
    }
    return QWidget::event(e);
}

void TfCanvas::keyPressEvent(QKeyEvent* e) {
    const Qt::KeyboardModifiers mods = e->modifiers() & (Qt::ControlModifier | Qt::ShiftModifier | Qt::AltModifier);
    const int key = e->key();
    if (mods == Qt::NoModifier) {
        switch (key) {
        case Qt::Key_R: setTool(Tool::Rectangle); return;
        case Qt::Key_L: setTool(Tool::Lasso); return;
        case Qt::Key_Delete:
        case Qt::Key_Backspace:
            if (selected_ >= 0) deleteRegion(selected_);
            return;
        case Qt::Key_Escape:
            if (drag_ == Drag::CreateRect || drag_ == Drag::CreateLasso) {
                drag_ = Drag::None;
                lasso_.clear();
                update();
            }
            return;
        default: break;
        }
    }
    if (mods & Qt::ControlModifier) {
        if (key == Qt::Key_Z && (mods & Qt::ShiftModifier)) {
            doc_->undoStack()->redo();
            return;
        }
        if (key == Qt::Key_Z) {
            doc_->undoStack()->undo();
            return;
        }
        if (key == Qt::Key_Y) {
            doc_->undoStack()->redo();
            return;
        }
    }
    QWidget::keyPressEvent(e);
}

void TfCanvas::leaveEvent(QEvent* e) {
    hoverValid_ = false;
    if (!hoverText_.isEmpty()) {
        hoverText_.clear();
        emit hoverTextChanged(hoverText_);
    }
    QWidget::leaveEvent(e);
}

void TfCanvas::updateHover(const QPointF& p) {
    QString text;
    const Scene& s = doc_->scene();
    const glm::dvec2 uv = toNormalized(p);
    hoverPos_ = p;
    hoverValid_ = true;
    if (s.embedding && uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0) {
        const EmbeddingBounds& b = s.embedding->bounds();
        const double x = b.minX + uv.x * (b.maxX - b.minX), y = b.minY + uv.y * (b.maxY - b.minY);
        text = tr("x %1, y %2").arg(x, 0, 'f', 3).arg(y, 0, 'f', 3);
        const TransferFunction& tf = doc_->tf();
        for (int i = tf.regionCount() - 1; i >= 0; --i) {
            const TfRegion& r = tf.region(i);
            if (r.hidden || !r.contains(uv)) continue; // a hidden region classifies nothing
            const std::int64_t n = counter_.count(r);
            const double pct = counter_.total() > 0 ? 100.0 * double(n) / double(counter_.total()) : 0.0;
            text += tr(" · region %1%2: %3 voxels (%4 %)")
                        .arg(i + 1)
                        .arg(r.name.empty() ? QString() : QStringLiteral(" “%1”").arg(qstr(r.name)))
                        .arg(n)
                        .arg(pct, 0, 'f', 1);
            break;
        }
    }
    if (text != hoverText_) {
        hoverText_ = text;
        emit hoverTextChanged(text);
    }
}

} // namespace mvr::ui
