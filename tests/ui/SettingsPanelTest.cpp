// docs/decisions.md D20: the settings panel IS the scene's RenderSettings — from the first frame
// (built from the scene, also when the scene arrives after the panel) and after every edit in
// either direction, the full-data parameters (D7) included.
#include "UiTestUtil.h"

#include "core/Error.h"
#include "ui/FullDataSettingsGroup.h"
#include "ui/SceneDocument.h"
#include "core/SettingsSchema.h"
#include "ui/SettingsForm.h"
#include "ui/SettingsPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTest>

#include <memory>

using namespace mvr;
using mvr::ui::SceneDocument;
using mvr::ui::SettingsPanel;

namespace {
constexpr double kShownTol = 0.5e-4 + 1e-12; // 4 decimals

RenderSettings nonDefault() {
    RenderSettings s;
    s.mode = RenderMode::MIP;
    s.stepSize = 0.25;
    s.clipMin = {0.1, 0.2, 0.3};
    s.clipMax = {0.9, 0.8, 0.7};
    s.ertThreshold = 0.95;
    s.shading = true;
    s.clutterRemoval = true;
    s.mipDimension = 3;
    s.emptySpaceSkipping = false;
    s.background = {0.2, 0.4, 0.6, 1.0};
    return s;
}

// Every full-data field away from both presets and from FullDataParams{}.
FullDataParams nonDefaultFullData() {
    FullDataParams f;
    f.backend = AnnBackend::FaissIvf;
    f.k = 5;
    f.M = 24;
    f.efConstruction = 150;
    f.ef = 40;
    f.nlist = 64;
    f.nprobe = 7;
    f.flannTrees = 3;
    f.flannChecks = 77;
    f.aggregation = Aggregation::Median;
    f.mstFilter = false;
    f.mstSlack = 0.3;
    f.indexCache = "/tmp/mvr-panel-test-cache";
    f.memoryBudgetMB = 64;
    f.threads = 3;
    f.skipMasked = false;
    f.waveErt = false;
    f.retireFactor = 0.45;
    f.refineSpread = 0.15;
    f.refineEf = 48;
    f.skipTightCells = false;
    f.tightCellDataEps = 2.5;
    f.tightCellEmbeddingEps = 0.25;
    f.seedFromCorner = true;
    f.fieldFactor = 3;
    f.exactMaxPoints = 777;
    f.mixtureSearch = false;
    f.librarySearch = true;
    return f;
}
} // namespace

#define AGREE(panel, doc)                                                                                            \
    do {                                                                                                             \
        const std::string diff = uitest::settingsDifference((panel).panelState(), (doc).scene().settings, kShownTol); \
        QVERIFY2(diff.empty(), diff.c_str());                                                                        \
    } while (0)

// What the full-data controls show, read over a base that differs from the scene in every field:
// a field without a control (or one the panel does not read) shows up.
#define FULL_DATA_SHOWN(panel, doc)                                                                               \
    do {                                                                                                          \
        const std::string shown = uitest::fullDataDifference((panel).fullDataGroup()->state(FullDataParams{}),    \
                                                             (doc).scene().settings.fullData, kShownTol);         \
        QVERIFY2(shown.empty(), shown.c_str());                                                                   \
    } while (0)

class SettingsPanelTest : public QObject {
    Q_OBJECT
private slots:
    void listsEveryMode() {
        SceneDocument doc;
        SettingsPanel panel(&doc);
        QCOMPARE(panel.modeBox()->count(), int(modeTable().size()));
        for (std::size_t i = 0; i < modeTable().size(); ++i)
            QCOMPARE(*parseRenderMode(panel.modeBox()->itemData(int(i)).toString().toStdString()), modeTable()[i].mode);
    }

    void agreesFromTheStart() {
        // Defaults (no data), then a scene with non-default settings arriving after construction.
        SceneDocument doc;
        SettingsPanel panel(&doc);
        AGREE(panel, doc);
        Scene s = uitest::phantomScene(10, 6);
        s.settings = nonDefault();
        doc.setScene(std::move(s));
        AGREE(panel, doc);
        QCOMPARE(panel.mipDimensionBox()->count(), 6);
        QVERIFY(panel.mipDimensionBox()->currentText().contains(QStringLiteral("channel3")));
        QVERIFY(panel.mipDimensionBox()->isEnabled()); // mip mode
        // A panel built after the scene is loaded agrees as well.
        SettingsPanel late(&doc);
        AGREE(late, doc);
        // Unusual values the spin boxes cannot show exactly are not rewritten by showing them.
        RenderSettings odd = doc.scene().settings;
        odd.stepSize = 0.123456789;
        doc.setSettings(odd);
        AGREE(panel, doc);
        QCOMPARE(doc.scene().settings.stepSize, 0.123456789);
        // Every value validation accepts can be shown: the boxes span exactly its ranges (an ERT
        // of 0.005 used to be valid and shown as 0.01).
        QCOMPARE(panel.stepBox()->minimum(), findSetting("step_size")->min);
        QCOMPARE(panel.stepBox()->maximum(), findSetting("step_size")->max);
        QCOMPARE(panel.ertBox()->minimum(), findSetting("ert_threshold")->min);
        QCOMPARE(panel.ertBox()->maximum(), findSetting("ert_threshold")->max);
        odd.ertThreshold = findSetting("ert_threshold")->min;
        doc.setSettings(odd);
        AGREE(panel, doc);
        odd.ertThreshold = findSetting("ert_threshold")->min / 2;
        QVERIFY_THROWS_EXCEPTION(mvr::InputError, odd.validate("test", 6));
    }

    void everyEditWritesTheScene() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(10, 6));
        SettingsPanel panel(&doc);
        panel.show();
        for (int i = 0; i < panel.modeBox()->count(); ++i) {
            panel.modeBox()->setCurrentIndex(i);
            QCOMPARE(doc.scene().settings.mode, modeTable()[std::size_t(i)].mode);
            const RenderMode m = modeTable()[std::size_t(i)].mode;
            QCOMPARE(panel.shadingBox()->isEnabled(), isMaterialMode(m) && m != RenderMode::MaterialFull);
            QCOMPARE(panel.clutterBox()->isEnabled(), isMaterialMode(m)); // clutter removal works in material-full
            // The SurfaceNets smoothing iterations: a schema row, enabled only in the mode that reads it.
            QSpinBox* smoothing = panel.form()->control<QSpinBox>("surfacenets_smoothing");
            QVERIFY(smoothing);
            QCOMPARE(smoothing->isEnabled(), m == RenderMode::MaterialSurfaceNets);
            AGREE(panel, doc);
        }
        panel.modeBox()->setCurrentIndex(panel.modeBox()->findData(QString("material-surfacenets")));
        QCOMPARE(doc.scene().settings.mode, RenderMode::MaterialSurfaceNets);
        panel.form()->control<QSpinBox>("surfacenets_smoothing")->setValue(7);
        QCOMPARE(doc.scene().settings.surfaceNetsSmoothing, 7);
        panel.stepBox()->setValue(0.75);
        QCOMPARE(doc.scene().settings.stepSize, 0.75);
        panel.clipMinBox(0)->setValue(0.2);
        QCOMPARE(doc.scene().settings.clipMin.x, 0.2);
        panel.clipMaxBox(1)->setValue(0.6);
        QCOMPARE(doc.scene().settings.clipMax.y, 0.6);
        // Moving a minimum past its maximum drags the maximum along (the scene stays valid).
        panel.clipMinBox(2)->setValue(0.5);
        panel.clipMaxBox(2)->setValue(0.3);
        QCOMPARE(doc.scene().settings.clipMin.z, 0.3);
        QCOMPARE(doc.scene().settings.clipMax.z, 0.3);
        panel.ertBox()->setValue(0.9);
        QCOMPARE(doc.scene().settings.ertThreshold, 0.9);
        panel.shadingBox()->setChecked(true);
        QCOMPARE(doc.scene().settings.shading, true);
        panel.clutterBox()->setChecked(true);
        QCOMPARE(doc.scene().settings.clutterRemoval, true);
        panel.emptySpaceBox()->setChecked(false);
        QCOMPARE(doc.scene().settings.emptySpaceSkipping, false);
        panel.mipDimensionBox()->setCurrentIndex(4);
        QCOMPARE(doc.scene().settings.mipDimension, 4);
        AGREE(panel, doc);
        QVERIFY(doc.isDirty());
        QVERIFY(panel.errorLabel()->isHidden());
    }

    void followsTheSceneWhenItChangesElsewhere() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(10, 6));
        SettingsPanel panel(&doc);
        doc.setSettings(nonDefault());
        AGREE(panel, doc);
        QCOMPARE(panel.stepBox()->value(), 0.25);
        QCOMPARE(panel.emptySpaceBox()->isChecked(), false);
    }

    void fullDataGroupShowsInFullModes() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(10, 6));
        SettingsPanel panel(&doc);
        panel.show();
        for (int i = 0; i < panel.modeBox()->count(); ++i) {
            panel.modeBox()->setCurrentIndex(i);
            QCOMPARE(panel.fullDataGroup()->isVisible(), isFullDataMode(doc.scene().settings.mode));
        }
        // Collapsing hides the controls, not the group.
        panel.modeBox()->setCurrentIndex(panel.modeBox()->findData(QStringLiteral("full")));
        ui::FullDataSettingsGroup* g = panel.fullDataGroup();
        QVERIFY(g->kBox()->isVisible());
        g->setExpanded(false);
        QVERIFY(g->isVisible());
        QVERIFY(!g->kBox()->isVisible());
        g->setExpanded(true);
        QVERIFY(g->kBox()->isVisible());
    }

    void fullDataAgreesBothWays() {
        // Scene → panel: a scene arriving with non-default parameters, then a change elsewhere.
        SceneDocument doc;
        SettingsPanel panel(&doc);
        Scene sc = uitest::phantomScene(10, 6);
        sc.settings.mode = RenderMode::MaterialFull;
        sc.settings.fullData = nonDefaultFullData();
        doc.setScene(std::move(sc));
        AGREE(panel, doc);
        FULL_DATA_SHOWN(panel, doc);
        ui::FullDataSettingsGroup* g = panel.fullDataGroup();
        QCOMPARE(g->nprobeBox()->value(), 7);
        QCOMPARE(g->indexCacheEdit()->text(), QStringLiteral("/tmp/mvr-panel-test-cache"));
        QVERIFY(g->nlistBox()->isEnabled()); // faiss-ivf
        QVERIFY(!g->efBox()->isEnabled());
        QVERIFY(!g->mstSlackBox()->isEnabled()); // MST filter off
        QVERIFY(!g->retireFactorBox()->isEnabled()); // wave ERT off
        RenderSettings s = doc.scene().settings;
        s.fullData = FullDataParams::reference();
        doc.setSettings(s);
        AGREE(panel, doc);
        QVERIFY(g->efBox()->isEnabled()); // hnsw
        QVERIFY(!g->nlistBox()->isEnabled());

        // Panel → scene: every control writes its own field.
        panel.show();
        const FullDataParams want = nonDefaultFullData();
        auto choose = [](QComboBox* box, const QVariant& data) { box->setCurrentIndex(box->findData(data)); };
        choose(g->backendBox(), QString::fromUtf8(annBackendName(want.backend).data()));
        g->kBox()->setValue(want.k);
        g->mBox()->setValue(want.M);
        g->efConstructionBox()->setValue(want.efConstruction);
        g->efBox()->setValue(want.ef);
        g->nlistBox()->setValue(want.nlist);
        g->nprobeBox()->setValue(want.nprobe);
        g->flannTreesBox()->setValue(want.flannTrees);
        g->flannChecksBox()->setValue(want.flannChecks);
        choose(g->aggregationBox(), QString::fromUtf8(aggregationName(want.aggregation).data()));
        g->mstSlackBox()->setValue(want.mstSlack);
        g->mstFilterBox()->setChecked(want.mstFilter);
        g->memoryBudgetBox()->setValue(want.memoryBudgetMB);
        g->threadsBox()->setValue(want.threads);
        g->skipMaskedBox()->setChecked(want.skipMasked);
        g->waveErtBox()->setChecked(want.waveErt);
        g->retireFactorBox()->setValue(want.retireFactor);
        g->refineSpreadBox()->setValue(want.refineSpread);
        g->refineEfBox()->setValue(want.refineEf);
        g->skipTightCellsBox()->setChecked(want.skipTightCells);
        g->tightDataEpsBox()->setValue(want.tightCellDataEps);
        g->tightEmbeddingEpsBox()->setValue(want.tightCellEmbeddingEps);
        g->seedFromCornerBox()->setChecked(want.seedFromCorner);
        choose(g->fieldFactorBox(), want.fieldFactor);
        g->exactMaxPointsBox()->setValue(want.exactMaxPoints);
        g->mixtureSearchBox()->setChecked(want.mixtureSearch);
        g->librarySearchBox()->setChecked(want.librarySearch);
        g->indexCacheEdit()->setFocus();
        g->indexCacheEdit()->selectAll();
        QTest::keyClicks(g->indexCacheEdit(), QString::fromStdString(want.indexCache));
        QTest::keyClick(g->indexCacheEdit(), Qt::Key_Return);
        const std::string wrong = uitest::fullDataDifference(doc.scene().settings.fullData, want, 0.0);
        QVERIFY2(wrong.empty(), wrong.c_str());
        AGREE(panel, doc);
        QVERIFY(panel.errorLabel()->isHidden());
    }

    void fullDataPresetsAndRanges() {
        SceneDocument doc;
        Scene sc = uitest::phantomScene(10, 6);
        sc.settings.mode = RenderMode::Full;
        sc.settings.fullData = nonDefaultFullData();
        doc.setScene(std::move(sc));
        SettingsPanel panel(&doc);
        panel.show();
        ui::FullDataSettingsGroup* g = panel.fullDataGroup();
        // A preset sets the algorithm; where and with what it runs stays.
        QTest::mouseClick(g->referenceButton(), Qt::LeftButton);
        FullDataParams want = FullDataParams::reference();
        want.indexCache = "/tmp/mvr-panel-test-cache";
        want.memoryBudgetMB = 64;
        want.threads = 3;
        std::string wrong = uitest::fullDataDifference(doc.scene().settings.fullData, want, 0.0);
        QVERIFY2(wrong.empty(), wrong.c_str());
        AGREE(panel, doc);
        QTest::mouseClick(g->defaultsButton(), Qt::LeftButton);
        FullDataParams def = FullDataParams::defaults();
        def.indexCache = want.indexCache;
        def.memoryBudgetMB = want.memoryBudgetMB;
        def.threads = want.threads;
        wrong = uitest::fullDataDifference(doc.scene().settings.fullData, def, 0.0);
        QVERIFY2(wrong.empty(), wrong.c_str());
        AGREE(panel, doc);

        // The controls clamp to RenderSettings::validate's ranges: typing past an end gives the
        // end, and the scene accepts it.
        struct Range {
            QAbstractSpinBox* box;
            double lo, hi;
        };
        const Range ranges[] = {{g->kBox(), 1, 256},
                                {g->mBox(), 2, 128},
                                {g->efConstructionBox(), 1, 4096},
                                {g->efBox(), 1, 4096},
                                {g->exactMaxPointsBox(), 0, 1 << 24},
                                {g->nlistBox(), 1, 1 << 20},
                                {g->nprobeBox(), 1, 1 << 20},
                                {g->flannTreesBox(), 1, 64},
                                {g->flannChecksBox(), 1, 1 << 20},
                                {g->mstSlackBox(), 0.0, 1.0},
                                {g->retireFactorBox(), 0.0, 1.0},
                                {g->refineSpreadBox(), 0.0, 1.0},
                                {g->refineEfBox(), 1, 4096},
                                {g->memoryBudgetBox(), 1, 1 << 20},
                                {g->threadsBox(), 0, 1024},
                                {g->tightDataEpsBox(), 0.0, 1e6},
                                {g->tightEmbeddingEpsBox(), 0.0, 1.0}};
        for (const Range& r : ranges) {
            if (auto* i = qobject_cast<QSpinBox*>(r.box)) {
                QCOMPARE(double(i->minimum()), r.lo);
                QCOMPARE(double(i->maximum()), r.hi);
                i->setValue(int(r.hi) + 1000);
                QCOMPARE(double(i->value()), r.hi);
            } else {
                auto* d = qobject_cast<QDoubleSpinBox*>(r.box);
                QVERIFY(d);
                QCOMPARE(d->minimum(), r.lo);
                QCOMPARE(d->maximum(), r.hi);
                d->setValue(r.hi * 2 + 1);
                QCOMPARE(d->value(), r.hi);
            }
            AGREE(panel, doc);
        }
        QCOMPARE(g->fieldFactorBox()->count(), 4); // off, 2, 3, 4 (1 is invalid)
        doc.scene().settings.validate("test", 6);
        QVERIFY(panel.errorLabel()->isHidden());
    }
};

MVR_UI_TEST(SettingsPanelTest);
#include "SettingsPanelTest.moc"
