#pragma once
// The full-data pipeline's parameters (FullDataParams, docs/decisions.md D7) as a collapsible group of the
// settings panel, with the presets "reference" and "default". Like the panel it holds no state of
// its own: setParams() sets the controls from the scene's parameters, a user edit emits edited()
// with the one change to apply, and state() reads the controls back. Ranges are those of
// RenderSettings::validate (and the scene JSON).
#include "core/RenderSettings.h"

#include <QWidget>

#include <functional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QToolButton;

namespace mvr::ui {

class FullDataSettingsGroup : public QWidget {
    Q_OBJECT
public:
    using Edit = std::function<void(FullDataParams&)>;

    explicit FullDataSettingsGroup(QWidget* parent = nullptr);

    void setParams(const FullDataParams& p); // controls ← parameters (emits nothing)
    // `base` with every field that has a control replaced by what the control shows.
    FullDataParams state(FullDataParams base) const;
    // A preset applied to `current`: the algorithm's fields from the preset; the index cache
    // folder, memory budget and thread count (where and with what it runs) stay.
    static FullDataParams applyPreset(const FullDataParams& preset, const FullDataParams& current);

    void setExpanded(bool on);
    bool isExpanded() const;

    QComboBox* backendBox() const { return backend_; }
    QSpinBox* kBox() const { return k_; }
    QSpinBox* mBox() const { return M_; }
    QSpinBox* efConstructionBox() const { return efC_; }
    QSpinBox* efBox() const { return ef_; }
    QSpinBox* exactMaxPointsBox() const { return exactMax_; }
    QSpinBox* nlistBox() const { return nlist_; }
    QSpinBox* nprobeBox() const { return nprobe_; }
    QSpinBox* flannTreesBox() const { return flannTrees_; }
    QSpinBox* flannChecksBox() const { return flannChecks_; }
    QComboBox* aggregationBox() const { return aggregation_; }
    QCheckBox* mstFilterBox() const { return mst_; }
    QDoubleSpinBox* mstSlackBox() const { return mstSlack_; }
    QDoubleSpinBox* retireFactorBox() const { return retire_; }
    QDoubleSpinBox* refineSpreadBox() const { return refineSpread_; }
    QSpinBox* refineEfBox() const { return refineEf_; }
    QCheckBox* skipMaskedBox() const { return skipMasked_; }
    QCheckBox* waveErtBox() const { return waveErt_; }
    QCheckBox* skipTightCellsBox() const { return skipTight_; }
    QDoubleSpinBox* tightDataEpsBox() const { return tightData_; }
    QDoubleSpinBox* tightEmbeddingEpsBox() const { return tightEmb_; }
    QCheckBox* seedFromCornerBox() const { return seed_; }
    QCheckBox* mixtureSearchBox() const { return mixture_; }
    QCheckBox* librarySearchBox() const { return librarySearch_; }
    QComboBox* fieldFactorBox() const { return field_; }
    QSpinBox* memoryBudgetBox() const { return memory_; }
    QSpinBox* threadsBox() const { return threads_; }
    QLineEdit* indexCacheEdit() const { return indexCache_; }
    QPushButton* referenceButton() const { return reference_; }
    QPushButton* defaultsButton() const { return defaults_; }

signals:
    void edited(const mvr::ui::FullDataSettingsGroup::Edit& apply);

private:
    void enableForBackend(AnnBackend b);
    QSpinBox* intBox(int lo, int hi, int FullDataParams::*field);
    QDoubleSpinBox* doubleBox(double lo, double hi, double step, double FullDataParams::*field);
    QCheckBox* checkBox(const QString& text, bool FullDataParams::*field);

    QToolButton* header_ = nullptr;
    QWidget* body_ = nullptr;
    QComboBox* backend_ = nullptr;
    QSpinBox *k_ = nullptr, *M_ = nullptr, *efC_ = nullptr, *ef_ = nullptr, *exactMax_ = nullptr, *nlist_ = nullptr, *nprobe_ = nullptr;
    QSpinBox *flannTrees_ = nullptr, *flannChecks_ = nullptr, *memory_ = nullptr, *threads_ = nullptr, *refineEf_ = nullptr;
    QComboBox* aggregation_ = nullptr;
    QCheckBox *mst_ = nullptr, *skipMasked_ = nullptr, *waveErt_ = nullptr, *skipTight_ = nullptr, *seed_ = nullptr,
              *mixture_ = nullptr, *librarySearch_ = nullptr;
    QDoubleSpinBox *mstSlack_ = nullptr, *retire_ = nullptr, *refineSpread_ = nullptr, *tightData_ = nullptr, *tightEmb_ = nullptr;
    QComboBox* field_ = nullptr;
    QLineEdit* indexCache_ = nullptr;
    QPushButton *reference_ = nullptr, *defaults_ = nullptr;
    bool updating_ = false;
};

} // namespace mvr::ui
