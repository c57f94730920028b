#include "ui/RegionListWidget.h"

#include "ui/QtConvert.h"
#include "ui/SceneDocument.h"
#include "ui/TfCanvas.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QPainter>
#include <QPixmap>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

namespace mvr::ui {

namespace {

QIcon swatch(const Rgba& c) {
    QPixmap pm(14, 14);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setPen(QColor(60, 60, 60));
    p.setBrush(opaque(c));
    p.drawRect(QRectF(0.5, 0.5, 13, 13));
    return QIcon(pm);
}

QTableWidgetItem* checkItem(const QString& tip) {
    auto* item = new QTableWidgetItem;
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable | Qt::ItemIsSelectable);
    item->setToolTip(tip);
    return item;
}

} // namespace

RegionListWidget::RegionListWidget(SceneDocument* doc, TfCanvas* canvas, QWidget* parent)
    : QWidget(parent), doc_(doc), canvas_(canvas) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(0, 0, 0, 0);
    root->setSpacing(2);
    table_ = new QTableWidget(0, ColumnCount, this);
    table_->setHorizontalHeaderLabels({tr("Region"), tr("Voxels"), tr("Hide"), tr("Solo")});
    table_->horizontalHeaderItem(NameColumn)
        ->setToolTip(tr("Double-click to rename. Later rows are drawn on top and win where regions overlap."));
    table_->horizontalHeaderItem(VoxelsColumn)
        ->setToolTip(tr("Voxels this region classifies (where regions overlap, the later one; masked voxels left out)"));
    table_->horizontalHeaderItem(HideColumn)->setToolTip(tr("A hidden region classifies nothing: it is not rendered"));
    table_->horizontalHeaderItem(SoloColumn)->setToolTip(tr("Show only this region (again: show all)"));
    table_->verticalHeader()->setVisible(true);
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    table_->horizontalHeader()->setSectionResizeMode(NameColumn, QHeaderView::Stretch);
    for (int c : {VoxelsColumn, HideColumn, SoloColumn})
        table_->horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
    // Four to eight rows; more scroll.
    const int rowH = table_->verticalHeader()->defaultSectionSize(), header = table_->horizontalHeader()->sizeHint().height();
    table_->setMinimumHeight(header + 4 * rowH + 4);
    table_->setMaximumHeight(header + 8 * rowH + 4);
    root->addWidget(table_);

    auto* buttons = new QHBoxLayout;
    up_ = new QToolButton(this);
    up_->setText(tr("▲ Up"));
    up_->setToolTip(tr("Move the region one row up (earlier: drawn below the next ones)"));
    down_ = new QToolButton(this);
    down_->setText(tr("▼ Down"));
    down_->setToolTip(tr("Move the region one row down (later: drawn on top where regions overlap)"));
    buttons->addWidget(up_);
    buttons->addWidget(down_);
    buttons->addStretch(1);
    root->addLayout(buttons);

    countTimer_ = new QTimer(this);
    countTimer_->setSingleShot(true);
    countTimer_->setInterval(kCountDelayMs);
    connect(countTimer_, &QTimer::timeout, this, &RegionListWidget::refreshCounts);

    connect(up_, &QToolButton::clicked, this, [this] { move(canvas_->selectedRegion(), -1); });
    connect(down_, &QToolButton::clicked, this, [this] { move(canvas_->selectedRegion(), +1); });
    connect(table_, &QTableWidget::itemChanged, this, &RegionListWidget::onItemChanged);
    connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) {
        if (!updating_) canvas_->setSelectedRegion(row);
    });
    connect(canvas_, &TfCanvas::selectionChanged, this, [this](int i) {
        if (updating_) return;
        const QSignalBlocker block(table_);
        if (i < 0)
            table_->clearSelection();
        else
            table_->selectRow(i);
        updateButtons();
    });
    connect(doc_, &SceneDocument::tfChanged, this, &RegionListWidget::rebuild);
    connect(doc_, &SceneDocument::dataChanged, this, &RegionListWidget::rebuild);
    rebuild();
}

void RegionListWidget::rebuild() {
    const TransferFunction& tf = doc_->tf();
    updating_ = true;
    {
        const QSignalBlocker block(table_);
        table_->setRowCount(tf.regionCount());
        for (int i = 0; i < tf.regionCount(); ++i) {
            const TfRegion& r = tf.region(i);
            auto* name = table_->item(i, NameColumn);
            if (!name) {
                name = new QTableWidgetItem;
                name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsEditable);
                table_->setItem(i, NameColumn, name);
                auto* voxels = new QTableWidgetItem;
                voxels->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
                voxels->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
                table_->setItem(i, VoxelsColumn, voxels);
                table_->setItem(i, HideColumn, checkItem(tr("Hide this region")));
                table_->setItem(i, SoloColumn, checkItem(tr("Show only this region")));
            }
            name->setText(qstr(r.name));
            name->setIcon(swatch(r.color));
            name->setToolTip(tr("Region %1 · material %1").arg(i + 1));
            table_->item(i, HideColumn)->setCheckState(r.hidden ? Qt::Checked : Qt::Unchecked);
            table_->item(i, SoloColumn)->setCheckState(isSolo(i) ? Qt::Checked : Qt::Unchecked);
            table_->item(i, VoxelsColumn)->setText(QStringLiteral("…"));
        }
        const int sel = canvas_->selectedRegion();
        if (sel >= 0 && sel < tf.regionCount())
            table_->selectRow(sel);
        else
            table_->clearSelection();
    }
    updating_ = false;
    updateButtons();
    countTimer_->start();
}

void RegionListWidget::refreshCounts() {
    countTimer_->stop();
    const TransferFunction& tf = doc_->tf();
    const std::vector<std::int64_t>& counts = canvas_->voxelCounter().classifiedCounts(tf);
    const QSignalBlocker block(table_);
    for (int i = 0; i < table_->rowCount() && std::size_t(i) < counts.size(); ++i)
        if (QTableWidgetItem* item = table_->item(i, VoxelsColumn)) item->setText(QString::number(counts[std::size_t(i)]));
}

std::int64_t RegionListWidget::shownCount(int i) const {
    const QTableWidgetItem* item = i >= 0 && i < table_->rowCount() ? table_->item(i, VoxelsColumn) : nullptr;
    bool ok = false;
    const qlonglong n = item ? item->text().toLongLong(&ok) : 0;
    return ok ? std::int64_t(n) : -1;
}

void RegionListWidget::updateButtons() {
    const int i = canvas_->selectedRegion(), n = doc_->tf().regionCount();
    up_->setEnabled(i > 0 && i < n);
    down_->setEnabled(i >= 0 && i + 1 < n);
}

void RegionListWidget::onItemChanged(QTableWidgetItem* item) {
    if (updating_) return;
    const int i = item->row();
    switch (item->column()) {
    case NameColumn: rename(i, item->text()); break;
    case HideColumn: setHidden(i, item->checkState() == Qt::Checked); break;
    case SoloColumn: solo(i); break;
    default: break;
    }
}

void RegionListWidget::rename(int i, const QString& name) {
    if (i < 0 || i >= doc_->tf().regionCount()) return;
    const std::string n = name.trimmed().toStdString();
    doc_->editTf(tr("Rename region"), [&](TransferFunction& tf) {
        TfRegion r = tf.region(i);
        r.name = n;
        tf.setRegion(i, r);
    });
    rebuild(); // an unchanged or refused name puts the stored one back
}

void RegionListWidget::setHidden(int i, bool hidden) {
    if (i < 0 || i >= doc_->tf().regionCount()) return;
    doc_->editTf(hidden ? tr("Hide region") : tr("Show region"), [&](TransferFunction& tf) { tf.setRegionHidden(i, hidden); });
    rebuild();
}

bool RegionListWidget::isSolo(int i) const {
    const TransferFunction& tf = doc_->tf();
    if (i < 0 || i >= tf.regionCount() || tf.regionCount() < 2 || tf.region(i).hidden) return false;
    for (int j = 0; j < tf.regionCount(); ++j)
        if (j != i && !tf.region(j).hidden) return false;
    return true;
}

void RegionListWidget::solo(int i) {
    if (i < 0 || i >= doc_->tf().regionCount()) return;
    const bool showAll = isSolo(i);
    doc_->editTf(showAll ? tr("Show all regions") : tr("Solo region"), [&](TransferFunction& tf) {
        for (int j = 0; j < tf.regionCount(); ++j) tf.setRegionHidden(j, showAll ? false : j != i);
    });
    rebuild();
}

void RegionListWidget::move(int i, int delta) {
    const int n = doc_->tf().regionCount(), to = i + delta;
    if (i < 0 || i >= n || to < 0 || to >= n) return;
    doc_->editTf(tr("Reorder regions"), [&](TransferFunction& tf) { tf.moveRegion(i, to); });
    canvas_->setSelectedRegion(to); // the selection follows the moved region
    rebuild();
}

} // namespace mvr::ui
