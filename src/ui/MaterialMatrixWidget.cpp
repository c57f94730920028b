#include "ui/MaterialMatrixWidget.h"

#include "ui/ColorPicker.h"
#include "ui/QtConvert.h"
#include "ui/SceneDocument.h"

#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QSignalBlocker>
#include <QStyledItemDelegate>
#include <QPushButton>
#include <QHBoxLayout>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace mvr::ui {

namespace {

constexpr int kCellKey = 50; // undo merge key for cell colour edits
constexpr int kColorRole = Qt::UserRole + 1;

// Cell colour (with its alpha) over a checkerboard; the diagonal (interior colours) gets a
// small diamond; the selected cell a thick frame.
class CellDelegate : public QStyledItemDelegate {
public:
    using QStyledItemDelegate::QStyledItemDelegate;
    void paint(QPainter* p, const QStyleOptionViewItem& opt, const QModelIndex& index) const override {
        const QRect r = opt.rect.adjusted(1, 1, -1, -1);
        p->save();
        const int c = std::max(3, r.width() / 4);
        for (int y = r.top(); y <= r.bottom(); y += c)
            for (int x = r.left(); x <= r.right(); x += c) {
                const bool dark = (((x - r.left()) / c + (y - r.top()) / c) % 2) != 0;
                p->fillRect(QRect(x, y, std::min(c, r.right() - x + 1), std::min(c, r.bottom() - y + 1)),
                            dark ? QColor(205, 205, 205) : QColor(250, 250, 250));
            }
        p->fillRect(r, index.data(kColorRole).value<QColor>());
        p->setRenderHint(QPainter::Antialiasing);
        if (index.row() == index.column()) {
            const QPointF m = QRectF(r).center();
            const double s = r.width() * 0.22;
            const QPointF pts[4] = {m + QPointF(0, -s), m + QPointF(s, 0), m + QPointF(0, s), m + QPointF(-s, 0)};
            p->setPen(QPen(QColor(40, 40, 40), 1));
            p->setBrush(QColor(255, 255, 255, 200));
            p->drawPolygon(pts, 4);
        }
        if (index.data(MaterialMatrixWidget::kCustomRole).toBool()) {
            // Custom (set by hand, does not follow the region colour): a dark corner triangle.
            const double t = r.width() * 0.42;
            const QPointF pts[3] = {QPointF(r.right() + 1 - t, r.top()), QPointF(r.right() + 1, r.top()),
                                    QPointF(r.right() + 1, r.top() + t)};
            p->setPen(QPen(QColor(250, 250, 250), 1));
            p->setBrush(QColor(20, 20, 20));
            p->drawPolygon(pts, 3);
        }
        if (opt.state & QStyle::State_Selected) {
            p->setBrush(Qt::NoBrush);
            p->setPen(QPen(QColor(20, 20, 20), 2));
            p->drawRect(QRectF(r).adjusted(1, 1, -1, -1));
        }
        p->restore();
    }
};

QColor headerText(const QColor& bg) { return bg.lightnessF() > 0.55 ? Qt::black : Qt::white; }

} // namespace

MaterialMatrixWidget::MaterialMatrixWidget(SceneDocument* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(4, 4, 4, 4);
    root->setSpacing(4);
    auto* help = new QLabel(tr("Row = from, column = to · 0 = air · ◇ = interior (diagonal) · ◥ = custom colour "
                               "(other cells follow their region's colour)"),
                            this);
    help->setWordWrap(true);
    root->addWidget(help);
    table_ = new QTableWidget(this);
    table_->setItemDelegate(new CellDelegate(table_));
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setSelectionBehavior(QAbstractItemView::SelectItems);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setShowGrid(false);
    table_->setFocusPolicy(Qt::StrongFocus);
    for (QHeaderView* h : {table_->horizontalHeader(), table_->verticalHeader()}) {
        h->setSectionResizeMode(QHeaderView::Fixed);
        h->setDefaultSectionSize(kCellSize);
        h->setMinimumSectionSize(kCellSize);
        h->setHighlightSections(true);
    }
    table_->verticalHeader()->setDefaultAlignment(Qt::AlignCenter);
    table_->horizontalHeader()->setDefaultAlignment(Qt::AlignCenter);
    table_->horizontalHeader()->setMinimumHeight(kCellSize);
    table_->verticalHeader()->setMinimumWidth(34);
    table_->setMinimumHeight(4 * kCellSize);
    root->addWidget(table_, 1);
    auto* cellRow = new QHBoxLayout;
    cellLabel_ = new QLabel(this);
    cellRow->addWidget(cellLabel_, 1);
    followButton_ = new QPushButton(tr("Follow region colour"), this);
    followButton_->setToolTip(tr("Give the selected cell its region's colour again (its alpha stays); it then "
                                 "follows that region's colour"));
    cellRow->addWidget(followButton_);
    root->addLayout(cellRow);
    connect(followButton_, &QPushButton::clicked, this, [this] {
        const int from = from_, to = to_;
        doc_->endMerge();
        doc_->editTf(tr("Cell %1 → %2 follows its region").arg(from).arg(to),
                     [&](TransferFunction& tf) { tf.resetTransition(from, to); });
    });
    picker_ = new ColorPicker(this);
    root->addWidget(picker_);

    connect(table_, &QTableWidget::currentCellChanged, this, [this](int row, int column) {
        if (updating_ || row < 0 || column < 0) return;
        from_ = row;
        to_ = column;
        doc_->endMerge();
        refreshPicker();
    });
    connect(picker_, &ColorPicker::colorEdited, this, [this](const QColor& c) {
        const int from = from_, to = to_;
        doc_->editTf(tr("Edit transition %1 → %2").arg(from).arg(to),
                     [&](TransferFunction& tf) { tf.setTransition(from, to, toRgba(c)); }, kCellKey);
    });
    connect(picker_, &ColorPicker::editFinished, doc_, &SceneDocument::endMerge);
    connect(doc_, &SceneDocument::tfChanged, this, &MaterialMatrixWidget::rebuild);
    rebuild();
}

void MaterialMatrixWidget::selectCell(int from, int to) {
    const int n = doc_->tf().transitions().order();
    if (from < 0 || to < 0 || from >= n || to >= n) return;
    table_->setCurrentCell(from, to);
    from_ = from;
    to_ = to;
    refreshPicker();
}

void MaterialMatrixWidget::rebuild() {
    const TransferFunction& tf = doc_->tf();
    const MaterialTransitionTable& t = tf.transitions();
    const int n = t.order();
    updating_ = true;
    if (table_->rowCount() != n) {
        table_->setRowCount(n);
        table_->setColumnCount(n);
        cellsValid_ = false;
    }
    for (int k = 0; k < n; ++k) {
        const QColor bg = k == 0 ? QColor(235, 235, 235) : opaque(tf.region(k - 1).color);
        const QString text = k == 0 ? tr("air") : QString::number(k);
        const QString tip = k == 0 ? tr("air (material 0)")
                                   : tr("material %1%2").arg(k).arg(tf.region(k - 1).name.empty()
                                                                        ? QString()
                                                                        : QStringLiteral(" “%1”").arg(qstr(tf.region(k - 1).name)));
        for (bool horizontal : {true, false}) {
            QTableWidgetItem* h = horizontal ? table_->horizontalHeaderItem(k) : table_->verticalHeaderItem(k);
            if (!h) {
                h = new QTableWidgetItem;
                if (horizontal)
                    table_->setHorizontalHeaderItem(k, h);
                else
                    table_->setVerticalHeaderItem(k, h);
            }
            h->setText(text);
            h->setToolTip(tip);
            h->setBackground(bg);
            h->setForeground(headerText(bg));
        }
    }
    // Cells only when the matrix (or a region colour, which decides which cells are custom)
    // changed: a region drag re-emits tfChanged on every mouse move.
    std::vector<Rgba> colors;
    for (const TfRegion& r : tf.regions()) colors.push_back(r.color);
    const bool cells = !cellsValid_ || cellsRevision_ != tf.transitionRevision() || colors != cellColors_;
    cellsValid_ = true;
    cellsRevision_ = tf.transitionRevision();
    cellColors_ = std::move(colors);
    for (int from = 0; from < n && cells; ++from)
        for (int to = 0; to < n; ++to) {
            QTableWidgetItem* it = table_->item(from, to);
            if (!it) {
                it = new QTableWidgetItem;
                it->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
                table_->setItem(from, to, it);
            }
            const Rgba& c = t.at(from, to);
            const bool custom = tf.transitionIsCustom(from, to);
            it->setData(kColorRole, toQColor(c));
            it->setData(kCustomRole, custom);
            const int source = to > 0 ? to : from;
            it->setToolTip(tr("%1 → %2%3: rgba(%4, %5, %6, %7)%8")
                               .arg(from)
                               .arg(to)
                               .arg(from == to ? tr(" (interior)") : tr(" (interface)"))
                               .arg(int(std::lround(c.r * 255)))
                               .arg(int(std::lround(c.g * 255)))
                               .arg(int(std::lround(c.b * 255)))
                               .arg(int(std::lround(c.a * 255)))
                               .arg(source == 0 ? QString()
                                    : custom    ? tr(" — custom colour (set by hand)")
                                                : tr(" — follows the colour of material %1").arg(source)));
        }
    if (from_ >= n || to_ >= n) from_ = to_ = 0;
    table_->setCurrentCell(from_, to_);
    updating_ = false;
    table_->viewport()->update();
    refreshPicker();
}

void MaterialMatrixWidget::refreshPicker() {
    const MaterialTransitionTable& t = doc_->tf().transitions();
    if (from_ >= t.order() || to_ >= t.order()) return;
    auto name = [](int k) { return k == 0 ? tr("air") : tr("material %1").arg(k); };
    cellLabel_->setText(tr("Cell %1 → %2 (%3)").arg(name(from_), name(to_), from_ == to_ ? tr("interior") : tr("interface")));
    picker_->setColor(toQColor(t.at(from_, to_)));
    followButton_->setEnabled(doc_->tf().transitionIsCustom(from_, to_));
}

} // namespace mvr::ui
