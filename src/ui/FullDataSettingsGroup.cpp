#include "ui/FullDataSettingsGroup.h"

#include "ui/QtConvert.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

namespace mvr::ui {

namespace {
constexpr AnnBackend kBackends[] = {AnnBackend::Hnsw,  AnnBackend::FaissIvf, AnnBackend::FaissHnsw, AnnBackend::FaissFlat,
                                    AnnBackend::Flann, AnnBackend::KdTree,   AnnBackend::Exact};
constexpr Aggregation kAggregations[] = {Aggregation::WeightedMean, Aggregation::Median, Aggregation::Nearest};
constexpr int kFieldFactors[] = {0, 2, 3, 4};
constexpr int kDecimals = 4; // as the settings panel

QString nameOf(std::string_view s) { return QString::fromLatin1(s.data(), qsizetype(s.size())); }

void compact(QAbstractSpinBox* s) {
    // The size hint follows the widest value of the range (up to 2^20 or 10^6): the group would
    // be wider than the rest of the panel. The field still grows with the panel.
    s->setMinimumWidth(s->fontMetrics().horizontalAdvance(QStringLiteral("0000.0000")) + 32);
}
} // namespace

QSpinBox* FullDataSettingsGroup::intBox(int lo, int hi, int FullDataParams::*field) {
    auto* s = new QSpinBox(body_);
    s->setRange(lo, hi);
    compact(s);
    s->setKeyboardTracking(false);
    connect(s, &QSpinBox::valueChanged, this, [this, field](int v) {
        if (!updating_) emit edited([field, v](FullDataParams& p) { p.*field = v; });
    });
    return s;
}

QDoubleSpinBox* FullDataSettingsGroup::doubleBox(double lo, double hi, double step, double FullDataParams::*field) {
    auto* s = new QDoubleSpinBox(body_);
    s->setDecimals(kDecimals);
    s->setRange(lo, hi);
    s->setSingleStep(step);
    compact(s);
    s->setKeyboardTracking(false);
    connect(s, &QDoubleSpinBox::valueChanged, this, [this, field](double v) {
        if (!updating_) emit edited([field, v](FullDataParams& p) { p.*field = v; });
    });
    return s;
}

QCheckBox* FullDataSettingsGroup::checkBox(const QString& text, bool FullDataParams::*field) {
    auto* c = new QCheckBox(text, body_);
    connect(c, &QCheckBox::toggled, this, [this, field](bool on) {
        if (!updating_) emit edited([field, on](FullDataParams& p) { p.*field = on; });
    });
    return c;
}

FullDataSettingsGroup::FullDataSettingsGroup(QWidget* parent) : QWidget(parent) {
    auto* root = new QVBoxLayout(this);
    root->setContentsMargins(0, 0, 0, 0);
    header_ = new QToolButton(this);
    header_->setText(tr("Full-data search"));
    header_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    header_->setCheckable(true);
    header_->setAutoRaise(true);
    root->addWidget(header_);
    body_ = new QWidget(this);
    root->addWidget(body_);
    auto* form = new QFormLayout(body_);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form->setVerticalSpacing(4);
    form->setContentsMargins(12, 0, 0, 0);

    auto* presets = new QHBoxLayout;
    reference_ = new QPushButton(tr("reference"), body_);
    reference_->setToolTip(tr("The reference plugin's parameters and search (hnswlib M 16, efC 32, ef 8, k 1, "
                                  "no skipping, hnswlib's own searchKnn)"));
    defaults_ = new QPushButton(tr("default"), body_);
    defaults_->setToolTip(tr("mvr's defaults, chosen by the run-time-vs-error benchmark"));
    presets->addWidget(reference_);
    presets->addWidget(defaults_);
    form->addRow(tr("Preset"), presets);

    backend_ = new QComboBox(body_);
    for (AnnBackend b : kBackends) backend_->addItem(nameOf(annBackendName(b)), int(b));
    form->addRow(tr("Backend"), backend_);
    k_ = intBox(1, 256, &FullDataParams::k);
    form->addRow(tr("k neighbours"), k_);
    M_ = intBox(2, 128, &FullDataParams::M);
    form->addRow(tr("HNSW M"), M_);
    efC_ = intBox(1, 4096, &FullDataParams::efConstruction);
    efC_->setToolTip(tr("efConstruction: candidate list size while the index is built"));
    form->addRow(tr("HNSW efC"), efC_);
    ef_ = intBox(1, 4096, &FullDataParams::ef);
    form->addRow(tr("HNSW ef"), ef_);
    refineSpread_ = doubleBox(0.0, 1.0, 0.01, &FullDataParams::refineSpread);
    refineSpread_->setSpecialValueText(tr("off"));
    refineSpread_->setToolTip(tr("Search a sample again (with the ef below) when its neighbours lie farther apart "
                                 "than this in the embedding (normalised units)"));
    form->addRow(tr("Search again above"), refineSpread_);
    refineEf_ = intBox(1, 4096, &FullDataParams::refineEf);
    form->addRow(tr("  with ef"), refineEf_);
    exactMax_ = intBox(0, 1 << 24, &FullDataParams::exactMaxPoints);
    exactMax_->setSpecialValueText(tr("never"));
    exactMax_->setSuffix(tr(" voxels"));
    exactMax_->setToolTip(tr("Volumes with at most this many unmasked voxels are searched exactly, whatever the backend"));
    form->addRow(tr("Exact search up to"), exactMax_);
    nlist_ = intBox(1, 1 << 20, &FullDataParams::nlist);
    form->addRow(tr("IVF nlist"), nlist_);
    nprobe_ = intBox(1, 1 << 20, &FullDataParams::nprobe);
    form->addRow(tr("IVF nprobe"), nprobe_);
    flannTrees_ = intBox(1, 64, &FullDataParams::flannTrees);
    form->addRow(tr("FLANN trees"), flannTrees_);
    flannChecks_ = intBox(1, 1 << 20, &FullDataParams::flannChecks);
    form->addRow(tr("FLANN checks"), flannChecks_);
    aggregation_ = new QComboBox(body_);
    for (Aggregation a : kAggregations) aggregation_->addItem(nameOf(aggregationName(a)), int(a));
    form->addRow(tr("Aggregation"), aggregation_);
    mst_ = checkBox(tr("MST filter"), &FullDataParams::mstFilter);
    form->addRow(mst_);
    mstSlack_ = doubleBox(0.0, 1.0, 0.01, &FullDataParams::mstSlack);
    mstSlack_->setToolTip(tr("In normalised embedding units"));
    form->addRow(tr("MST slack"), mstSlack_);
    skipMasked_ = checkBox(tr("Skip masked samples"), &FullDataParams::skipMasked);
    form->addRow(skipMasked_);
    waveErt_ = checkBox(tr("Early ray termination per wave"), &FullDataParams::waveErt);
    form->addRow(waveErt_);
    retire_ = doubleBox(0.0, 1.0, 0.05, &FullDataParams::retireFactor);
    retire_->setToolTip(tr("A ray stops being resolved once it lets through at most this fraction of the light "
                           "at which compositing stops (1 − ERT threshold): below 1, a little past that point"));
    form->addRow(tr("Retire at light ×"), retire_);
    skipTight_ = checkBox(tr("Skip tight cells"), &FullDataParams::skipTightCells);
    form->addRow(skipTight_);
    tightData_ = doubleBox(0.0, 1e6, 0.05, &FullDataParams::tightCellDataEps);
    tightData_->setToolTip(tr("Tight cells: data threshold, relative to the data's RMS spread"));
    form->addRow(tr("Tight data ε"), tightData_);
    tightEmb_ = doubleBox(0.0, 1.0, 0.01, &FullDataParams::tightCellEmbeddingEps);
    tightEmb_->setToolTip(tr("Tight cells: embedding threshold, in normalised embedding units"));
    form->addRow(tr("Tight embedding ε"), tightEmb_);
    seed_ = checkBox(tr("Seed from the nearest corner"), &FullDataParams::seedFromCorner);
    form->addRow(seed_);
    mixture_ = checkBox(tr("Share corner products in exact searches"), &FullDataParams::mixtureSearch);
    mixture_->setToolTip(tr("Exact (faiss Flat) searches of one cell's samples reuse its corners' dot products"));
    form->addRow(mixture_);
    librarySearch_ = checkBox(tr("hnswlib's own search (the reference plugin's)"), &FullDataParams::librarySearch);
    librarySearch_->setToolTip(tr("hnsw: search with hnswlib's searchKnn instead of mvr's faster search; the same "
                                  "neighbours, slower"));
    form->addRow(librarySearch_);
    field_ = new QComboBox(body_);
    for (int f : kFieldFactors) field_->addItem(f == 0 ? tr("off") : tr("%1× voxels").arg(f), f);
    field_->setToolTip(tr("Precompute a camera-independent position field instead of searching per frame"));
    form->addRow(tr("Position field"), field_);
    memory_ = intBox(1, 1 << 20, &FullDataParams::memoryBudgetMB);
    memory_->setSuffix(tr(" MB"));
    memory_->setToolTip(tr("In-flight memory per batch; smaller batches show progress in finer steps"));
    form->addRow(tr("Memory budget"), memory_);
    threads_ = intBox(0, 1024, &FullDataParams::threads);
    threads_->setSpecialValueText(tr("all cores"));
    form->addRow(tr("Threads"), threads_);
    indexCache_ = new QLineEdit(body_);
    indexCache_->setPlaceholderText(tr("user cache directory"));
    form->addRow(tr("Index cache"), indexCache_);

    connect(header_, &QToolButton::toggled, this, &FullDataSettingsGroup::setExpanded);
    connect(backend_, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (updating_ || i < 0) return;
        const AnnBackend b = AnnBackend(backend_->itemData(i).toInt());
        enableForBackend(b);
        emit edited([b](FullDataParams& p) { p.backend = b; });
    });
    connect(aggregation_, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (updating_ || i < 0) return;
        const Aggregation a = Aggregation(aggregation_->itemData(i).toInt());
        emit edited([a](FullDataParams& p) { p.aggregation = a; });
    });
    connect(field_, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (updating_ || i < 0) return;
        const int f = field_->itemData(i).toInt();
        emit edited([f](FullDataParams& p) { p.fieldFactor = f; });
    });
    connect(indexCache_, &QLineEdit::editingFinished, this, [this] {
        // Also sent when the field merely loses focus: only a typed change is an edit.
        if (updating_ || !indexCache_->isModified()) return;
        indexCache_->setModified(false);
        const std::string dir = indexCache_->text().toStdString();
        emit edited([dir](FullDataParams& p) { p.indexCache = dir; });
    });
    connect(reference_, &QPushButton::clicked, this, [this] {
        emit edited([](FullDataParams& p) { p = applyPreset(FullDataParams::reference(), p); });
    });
    connect(defaults_, &QPushButton::clicked, this, [this] {
        emit edited([](FullDataParams& p) { p = applyPreset(FullDataParams::defaults(), p); });
    });
    setExpanded(true);
}

FullDataParams FullDataSettingsGroup::applyPreset(const FullDataParams& preset, const FullDataParams& current) {
    FullDataParams p = preset;
    p.indexCache = current.indexCache;
    p.memoryBudgetMB = current.memoryBudgetMB;
    p.threads = current.threads;
    return p;
}

void FullDataSettingsGroup::setExpanded(bool on) {
    const QSignalBlocker b(header_);
    header_->setChecked(on);
    header_->setArrowType(on ? Qt::DownArrow : Qt::RightArrow);
    body_->setVisible(on);
}

bool FullDataSettingsGroup::isExpanded() const { return header_->isChecked(); }

void FullDataSettingsGroup::enableForBackend(AnnBackend b) {
    const bool hnsw = b == AnnBackend::Hnsw || b == AnnBackend::FaissHnsw;
    M_->setEnabled(hnsw);
    efC_->setEnabled(hnsw);
    ef_->setEnabled(hnsw);
    refineSpread_->setEnabled(hnsw);
    refineEf_->setEnabled(hnsw);
    librarySearch_->setEnabled(b == AnnBackend::Hnsw);
    nlist_->setEnabled(b == AnnBackend::FaissIvf);
    nprobe_->setEnabled(b == AnnBackend::FaissIvf);
    flannTrees_->setEnabled(b == AnnBackend::Flann);
    flannChecks_->setEnabled(b == AnnBackend::Flann);
}

void FullDataSettingsGroup::setParams(const FullDataParams& p) {
    updating_ = true;
    backend_->setCurrentIndex(backend_->findData(int(p.backend)));
    k_->setValue(p.k);
    M_->setValue(p.M);
    efC_->setValue(p.efConstruction);
    ef_->setValue(p.ef);
    exactMax_->setValue(p.exactMaxPoints);
    nlist_->setValue(p.nlist);
    nprobe_->setValue(p.nprobe);
    flannTrees_->setValue(p.flannTrees);
    flannChecks_->setValue(p.flannChecks);
    aggregation_->setCurrentIndex(aggregation_->findData(int(p.aggregation)));
    mst_->setChecked(p.mstFilter);
    mstSlack_->setValue(p.mstSlack);
    mstSlack_->setEnabled(p.mstFilter);
    skipMasked_->setChecked(p.skipMasked);
    waveErt_->setChecked(p.waveErt);
    retire_->setValue(p.retireFactor);
    refineSpread_->setValue(p.refineSpread);
    refineEf_->setValue(p.refineEf);
    retire_->setEnabled(p.waveErt);
    skipTight_->setChecked(p.skipTightCells);
    tightData_->setValue(p.tightCellDataEps);
    tightEmb_->setValue(p.tightCellEmbeddingEps);
    seed_->setChecked(p.seedFromCorner);
    mixture_->setChecked(p.mixtureSearch);
    librarySearch_->setChecked(p.librarySearch);
    field_->setCurrentIndex(field_->findData(p.fieldFactor));
    memory_->setValue(p.memoryBudgetMB);
    threads_->setValue(p.threads);
    indexCache_->setText(qstr(p.indexCache));
    enableForBackend(p.backend);
    updating_ = false;
}

FullDataParams FullDataSettingsGroup::state(FullDataParams p) const {
    p.backend = AnnBackend(backend_->currentData().toInt());
    p.k = k_->value();
    p.M = M_->value();
    p.efConstruction = efC_->value();
    p.ef = ef_->value();
    p.exactMaxPoints = exactMax_->value();
    p.nlist = nlist_->value();
    p.nprobe = nprobe_->value();
    p.flannTrees = flannTrees_->value();
    p.flannChecks = flannChecks_->value();
    p.aggregation = Aggregation(aggregation_->currentData().toInt());
    p.mstFilter = mst_->isChecked();
    p.mstSlack = mstSlack_->value();
    p.skipMasked = skipMasked_->isChecked();
    p.waveErt = waveErt_->isChecked();
    p.retireFactor = retire_->value();
    p.refineSpread = refineSpread_->value();
    p.refineEf = refineEf_->value();
    p.skipTightCells = skipTight_->isChecked();
    p.tightCellDataEps = tightData_->value();
    p.tightCellEmbeddingEps = tightEmb_->value();
    p.seedFromCorner = seed_->isChecked();
    p.mixtureSearch = mixture_->isChecked();
    p.librarySearch = librarySearch_->isChecked();
    p.fieldFactor = field_->currentData().toInt();
    p.memoryBudgetMB = memory_->value();
    p.threads = threads_->value();
    p.indexCache = indexCache_->text().toStdString();
    return p;
}

} // namespace mvr::ui
