// A.2.11: the settings panel IS the scene's RenderSettings — from the first frame (built from the
// scene, also when the scene arrives after the panel) and after every edit in either direction.
#include "UiTestUtil.h"

#include "ui/SceneDocument.h"
#include "ui/SettingsPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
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
} // namespace

#define AGREE(panel, doc)                                                                                            \
    do {                                                                                                             \
        const std::string diff = uitest::settingsDifference((panel).panelState(), (doc).scene().settings, kShownTol); \
        QVERIFY2(diff.empty(), diff.c_str());                                                                        \
    } while (0)

class SettingsPanelTest : public QObject {
    Q_OBJECT
private slots:
    void listsEveryMode() {
        SceneDocument doc;
        SettingsPanel panel(&doc);
        QCOMPARE(panel.modeBox()->count(), int(kAllRenderModes.size()));
        for (std::size_t i = 0; i < kAllRenderModes.size(); ++i)
            QCOMPARE(RenderMode(panel.modeBox()->itemData(int(i)).toInt()), kAllRenderModes[i]);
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
    }

    void everyEditWritesTheScene() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(10, 6));
        SettingsPanel panel(&doc);
        panel.show();
        for (int i = 0; i < panel.modeBox()->count(); ++i) {
            panel.modeBox()->setCurrentIndex(i);
            QCOMPARE(doc.scene().settings.mode, kAllRenderModes[std::size_t(i)]);
            QCOMPARE(panel.shadingBox()->isEnabled(), isMaterialMode(kAllRenderModes[std::size_t(i)]));
            AGREE(panel, doc);
        }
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
};

MVR_UI_TEST(SettingsPanelTest);
#include "SettingsPanelTest.moc"
