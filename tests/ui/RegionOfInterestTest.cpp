// Volume ▸ Load region… without GL (offscreen): a scene opened at level 4, a region loaded at full
// resolution through RegionOfInterestLoader and RegionOfInterestDialog. The oracles are the files
// read independently (io::readVolume / io::readEmbedding) and index arithmetic written out here,
// not VolumeRegion's own functions.
#include "RegionTestUtil.h"
#include "UiTestUtil.h"

#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"
#include "ui/RegionOfInterest.h"
#include "ui/RegionOfInterestDialog.h"
#include "ui/RegionOfInterestLoader.h"
#include "ui/RegionOfInterestView.h"
#include "ui/SceneDocument.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonArray>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <memory>

using namespace mvr;

namespace {

constexpr int kSize = 64, kDims = 3, kCoarse = 4;

bool waitLoaded(ui::RegionOfInterestLoader& l) {
    return QTest::qWaitFor([&] { return !l.busy() && l.runningReads() == 0; }, 30000);
}

// A TF region inside the phantom's embedding, so the TF is not the phantom's default only.
void addRegion(ui::SceneDocument& doc, double x) {
    QVERIFY(doc.editTf(QStringLiteral("add"), [x](TransferFunction& tf) {
        TfRegion r;
        r.rectMin = {x, 0.2};
        r.rectMax = {x + 0.1, 0.4};
        r.color = {0.9f, 0.1f, 0.2f, 0.5f};
        tf.addRegion(r);
    }));
}

} // namespace

class RegionOfInterestTest : public QObject {
    Q_OBJECT
    QTemporaryDir dir_;
    uitest::RegionScenes files_;

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        files_ = uitest::writeRegionScenes(dir_.path(), kSize, kDims, kCoarse);
    }

    // (a) + (b): the region at f = 1 is the crop of the file; its embedding rows are the region's
    // rows; the TF, settings and file are unchanged; Back to overview and TF edits both ways.
    void regionAtFullResolutionIsTheCrop() {
        ui::SceneDocument doc;
        doc.loadFile(files_.coarse);
        QCOMPARE(doc.scene().volume->size(), (VolumeSize{16, 16, 16}));
        addRegion(doc, 0.5);
        const TransferFunction tfBefore = doc.tf();
        const RenderSettings settingsBefore = doc.scene().settings;
        const auto coarseVolume = doc.scene().volume;
        ui::RegionOfInterestLoader loader(&doc);
        QVERIFY(loader.unavailableReason().isEmpty());
        QSignalSpy done(&loader, &ui::RegionOfInterestLoader::finished);
        VolumeRegion r;
        r.min = {16, 8, 20};
        r.max = {48, 40, 52};
        r.downsample = 1;
        QVERIFY(loader.load(r));
        QVERIFY(loader.busy());
        QVERIFY(waitLoaded(loader));
        QCOMPARE(done.count(), 1);
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));

        // The oracle: the whole files, read here.
        const Volume full = io::readVolume(files_.volumeFile.toStdString());
        const Embedding fullE = io::readEmbedding(files_.embeddingFile.toStdString(), full.voxelCount());
        const Volume& v = *doc.scene().volume;
        const Embedding& e = *doc.scene().embedding;
        QCOMPARE(v.size(), (VolumeSize{32, 32, 32}));
        QCOMPARE(v.dims(), kDims);
        QCOMPARE(e.size(), v.voxelCount());
        std::int64_t bad = 0, badRows = 0;
        for (int z = 0; z < 32; ++z)
            for (int y = 0; y < 32; ++y)
                for (int x = 0; x < 32; ++x) {
                    const std::int64_t i = x + 32 * (y + 32 * std::int64_t(z));
                    const std::int64_t src = (16 + x) + kSize * ((8 + y) + kSize * std::int64_t(20 + z));
                    for (int k = 0; k < kDims; ++k) bad += v.voxel(i)[k] != full.voxel(src)[k];
                    badRows += e.at(i) != fullE.at(src);
                }
        QCOMPARE(bad, 0);
        QCOMPARE(badRows, 0);
        // The embedding keeps the file's bounds: the TF's coordinates mean what they meant.
        QCOMPARE(e.bounds().minX, fullE.bounds().minX);
        QCOMPARE(e.bounds().maxY, fullE.bounds().maxY);
        QCOMPARE(v.spacing(), full.spacing());
        QCOMPARE(v.origin().x, full.origin().x + 16 * full.spacing().x);

        QVERIFY(doc.tf() == tfBefore);
        QVERIFY(doc.scene().settings == settingsBefore);
        QCOMPARE(doc.scene().region, r);
        QCOMPARE(doc.filePath(), files_.coarse);
        QVERIFY(doc.isDirty()); // the file says level 4
        QVERIFY(doc.cameraIsFraming()); // re-fitted to the region
        QVERIFY(loader.hasOverview());
        QCOMPARE(loader.overviewRegion().downsample, kCoarse);

        // A TF edit at the region's level is kept going back, and the overview's data are the very
        // ones shown before (not re-read).
        addRegion(doc, 0.1);
        const TransferFunction edited = doc.tf();
        QVERIFY(!(edited == tfBefore));
        loader.backToOverview();
        QVERIFY(doc.scene().volume == coarseVolume);
        QCOMPARE(doc.scene().region.downsample, kCoarse);
        QVERIFY(doc.tf() == edited);
        QVERIFY(!loader.hasOverview());
        // Undo still works across the switch (the TF history is kept).
        doc.undoStack()->undo();
        QVERIFY(doc.tf() == tfBefore);
    }

    // (c) Cancel leaves the previous scene as it was; without Cancel the same load changes it.
    void cancelLeavesThePreviousScene() {
        ui::SceneDocument doc;
        doc.loadFile(files_.coarse);
        const Scene before = doc.scene();
        ui::RegionOfInterestLoader loader(&doc);
        QSignalSpy data(&doc, &ui::SceneDocument::dataChanged);
        QSignalSpy done(&loader, &ui::RegionOfInterestLoader::finished);
        QSignalSpy cancelled(&loader, &ui::RegionOfInterestLoader::cancelled);
        VolumeRegion r;
        r.min = {0, 0, 0};
        r.max = {32, 32, 32};
        QVERIFY(loader.load(r));
        loader.cancel(); // before the event loop could deliver the result
        QVERIFY(!loader.busy());
        QCOMPARE(cancelled.count(), 1);
        QVERIFY(waitLoaded(loader));
        QTest::qWait(50); // the read's queued result, dropped
        QCOMPARE(data.count(), 0);
        QCOMPARE(done.count(), 0);
        QVERIFY(doc.scene().volume == before.volume);
        QVERIFY(doc.scene().embedding == before.embedding);
        QVERIFY(doc.scene().sameDescription(before));
        QVERIFY(!doc.isDirty());
        QVERIFY(!loader.hasOverview());

        // The control: the same load, not cancelled, does change the scene.
        QVERIFY(loader.load(r));
        QVERIFY(waitLoaded(loader));
        QTRY_COMPARE(done.count(), 1);
        QCOMPARE(data.count(), 1);
        QCOMPARE(doc.scene().volume->size(), (VolumeSize{32, 32, 32}));
    }

    // (d) A box dragged on the projection is the voxel box the arithmetic of the picture gives;
    // the estimate and Load use it.
    void dragOnTheProjectionGivesTheVoxelBox() {
        ui::SceneDocument doc;
        doc.loadFile(files_.coarse);
        ui::RegionOfInterestLoader loader(&doc);
        ui::RegionOfInterestDialog dlg(&loader);
        dlg.resize(900, 600);
        dlg.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dlg));
        ui::RegionOfInterestView* view = dlg.projectionView();
        QCOMPARE(view->image().size(), QSize(16, 16)); // one pixel per shown voxel
        {   // The picture shows the phantom: its darkest and brightest grey are the ends of the scale.
            int lo = 255, hi = 0;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 16; ++x) lo = std::min(lo, qGray(view->image().pixel(x, y))), hi = std::max(hi, qGray(view->image().pixel(x, y)));
            QCOMPARE(lo, 0);
            QCOMPARE(hi, 255);
        }
        // At first the box is the whole volume.
        QCOMPARE(dlg.region().min, glm::ivec3(0));
        QCOMPARE(dlg.region().max, glm::ivec3(-1));

        // The picture spans the file's 64 voxels on x and y: a point at fraction a of its width is
        // file voxel round(64·a).
        const QRectF rect = view->imageRect();
        const auto at = [&](double ax, double ay) {
            return QPointF(rect.left() + ax * rect.width(), rect.top() + ay * rect.height()).toPoint();
        };
        const QPoint from = at(0.75, 0.125), to = at(0.25, 0.625); // dragged right-to-left: any corner order
        const auto expect = [&](double a, double extent) { return int(std::lround(a * extent)); };
        // The widget's integer pixels: the fraction they really are.
        const double fx0 = (from.x() - rect.left()) / rect.width(), fx1 = (to.x() - rect.left()) / rect.width();
        const double fy0 = (from.y() - rect.top()) / rect.height(), fy1 = (to.y() - rect.top()) / rect.height();
        QTest::mousePress(view, Qt::LeftButton, {}, from);
        QTest::mouseMove(view, at(0.5, 0.4));
        QTest::mouseMove(view, to);
        QTest::mouseRelease(view, Qt::LeftButton, {}, to);
        const VolumeRegion r = dlg.region();
        const glm::ivec3 wantMin(expect(fx1, kSize), expect(fy0, kSize), 0);
        const glm::ivec3 wantMax(expect(fx0, kSize), expect(fy1, kSize), -1);
        qInfo("dragged box x %d:%d y %d:%d (want %d:%d, %d:%d)", r.min.x, r.max.x, r.min.y, r.max.y, wantMin.x, wantMax.x,
              wantMin.y, wantMax.y);
        QCOMPARE(r.min, wantMin);
        QCOMPARE(r.max, wantMax);
        QCOMPARE(wantMin, glm::ivec3(16, 8, 0)); // the fractions chosen are whole voxels here
        QCOMPARE(wantMax, glm::ivec3(48, 40, -1));
        QCOMPARE(r.downsample, 1);

        // The estimate: 32 × 32 × 64 voxels at f = 1; at f = 3 ⌈32/3⌉ × ⌈32/3⌉ × ⌈64/3⌉.
        QVERIFY2(dlg.estimateText().contains(QStringLiteral("32×32×64 = 65536 voxels")), qPrintable(dlg.estimateText()));
        QVERIFY(doc.scene().volume->hasMask()); // the phantom's mask: a byte per voxel more
        const std::uint64_t bytes = 65536ull * (4 * kDims + 8 + 1);
        QVERIFY2(dlg.estimateText().contains(QString::fromStdString(ui::byteText(bytes))), qPrintable(dlg.estimateText()));
        dlg.setLevel(3);
        QVERIFY2(dlg.estimateText().contains(QStringLiteral("11×11×22 = 2662 voxels")), qPrintable(dlg.estimateText()));
        dlg.setLevel(1);

        // Load (the button): the document shows that box; the dialog closes accepted.
        QTest::mouseClick(dlg.loadButton(), Qt::LeftButton);
        QVERIFY(waitLoaded(loader));
        QTRY_COMPARE(dlg.result(), int(QDialog::Accepted));
        QCOMPARE(doc.scene().region.min, glm::ivec3(16, 8, 0));
        QCOMPARE(doc.scene().region.max, glm::ivec3(48, 40, -1));
        QCOMPARE(doc.scene().volume->size(), (VolumeSize{32, 32, 64}));

        // On the region (level 1, x from 16 to 48): the picture's edges are file voxels 16 and 48.
        ui::RegionOfInterestDialog again(&loader);
        again.resize(700, 500);
        again.show();
        QVERIFY(QTest::qWaitForWindowExposed(&again));
        ui::RegionOfInterestView* v2 = again.projectionView();
        const QRectF r2 = v2->imageRect();
        const QPoint a(int(r2.left() + 0.5 * r2.width()), int(r2.top() + 0.5 * r2.height()));
        const QPoint b(int(r2.right() - 1), int(r2.bottom() - 1));
        QTest::mousePress(v2, Qt::LeftButton, {}, a);
        QTest::mouseMove(v2, b);
        QTest::mouseRelease(v2, Qt::LeftButton, {}, b);
        const auto file = [](double p, double left, double width, int lo, int n) {
            return std::clamp(int(std::lround(lo + (p - left) / width * n)), lo, lo + n);
        };
        QCOMPARE(again.region().min.x, file(a.x(), r2.left(), r2.width(), 16, 32));
        QCOMPARE(again.region().max.x, file(b.x(), r2.left(), r2.width(), 16, 32));
        QCOMPARE(again.region().min.y, file(a.y(), r2.top(), r2.height(), 8, 32));
        QCOMPARE(again.region().max.y, file(b.y(), r2.top(), r2.height(), 8, 32));
        again.reject();
    }

    // The scene saved after a region records volume.region; reopening shows the same.
    void savedSceneRecordsTheRegion() {
        ui::SceneDocument doc;
        doc.loadFile(files_.coarse);
        ui::RegionOfInterestLoader loader(&doc);
        VolumeRegion r;
        r.min = {4, 10, 0};
        r.max = {36, -1, 30};
        r.downsample = 2;
        QVERIFY(loader.load(r));
        QVERIFY(waitLoaded(loader));
        QTRY_COMPARE(doc.scene().region, r);
        const QString out = dir_.path() + QStringLiteral("/saved-region.json");
        doc.save(out);
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QJsonObject region = QJsonDocument::fromJson(f.readAll()).object()["volume"].toObject()["region"].toObject();
        QCOMPARE(region["min"].toArray(), (QJsonArray{4, 10, 0}));
        QCOMPARE(region["max"].toArray(), (QJsonArray{36, -1, 30}));
        QCOMPARE(region["downsample"].toInt(), 2);
        ui::SceneDocument reopened;
        reopened.loadFile(out);
        QCOMPARE(reopened.scene().region, r);
        QCOMPARE(reopened.scene().volume->size(), (VolumeSize{16, 27, 15}));
        QVERIFY(reopened.scene().volume->values() == doc.scene().volume->values());
        QVERIFY(reopened.tf() == doc.tf());
    }

    // Bad cases: data no file backs, a vanished file (the error names it; nothing changes), a
    // level out of range.
    void refusalsAndErrorsChangeNothing() {
        ui::SceneDocument gen;
        PhantomParams p;
        p.size = 8;
        gen.newPhantom(p);
        ui::RegionOfInterestLoader genLoader(&gen);
        QVERIFY(genLoader.unavailableReason().contains(QStringLiteral("save")));
        QString why;
        QVERIFY(!genLoader.load(VolumeRegion{}, &why));
        QVERIFY(!why.isEmpty());
        {
            ui::RegionOfInterestDialog dlg(&genLoader);
            QVERIFY(!dlg.loadButton()->isEnabled());
            QVERIFY(dlg.messageText().contains(QStringLiteral("save")));
        }

        QTemporaryDir d;
        const uitest::RegionScenes moved = uitest::writeRegionScenes(d.path(), 16, 2, 2);
        ui::SceneDocument doc;
        doc.loadFile(moved.coarse);
        const Scene before = doc.scene();
        ui::RegionOfInterestLoader loader(&doc);
        QSignalSpy done(&loader, &ui::RegionOfInterestLoader::finished);
        QVERIFY(QFile::rename(moved.volumeFile, moved.volumeFile + QStringLiteral(".gone")));
        VolumeRegion r;
        r.max = {8, 8, 8};
        QVERIFY(loader.load(r));
        QVERIFY(waitLoaded(loader));
        QTRY_COMPARE(done.count(), 1);
        QVERIFY(!done[0][0].toBool());
        QVERIFY2(done[0][1].toString().contains(QStringLiteral("full.volume.nrrd")), qPrintable(done[0][1].toString()));
        QVERIFY(doc.scene().volume == before.volume && doc.scene().sameDescription(before));
        QVERIFY(QFile::rename(moved.volumeFile + QStringLiteral(".gone"), moved.volumeFile));

        // A box past the file's end (the extent was known only to within f): loadSceneData's
        // InputError names the field.
        r.min = {0, 0, 0};
        r.max = {17, 8, 8};
        QVERIFY(loader.load(r));
        QVERIFY(waitLoaded(loader));
        QTRY_COMPARE(done.count(), 2);
        QVERIFY(!done[1][0].toBool());
        QVERIFY2(done[1][1].toString().contains(QStringLiteral("volume.region.max")), qPrintable(done[1][1].toString()));
        QVERIFY(doc.scene().volume == before.volume && doc.scene().sameDescription(before));
    }

    // The frame arithmetic on its own, against values worked out by hand.
    void frameArithmetic() {
        VolumeRegion shown;
        shown.min = {8, 0, 3};
        shown.max = {40, -1, 20};
        shown.downsample = 4;
        // x: [8, 40) → 8 voxels; y: to the end, 10 shown voxels (a file of 37..40); z: [3, 20) → 5.
        const ui::RegionFrame fr = ui::regionFrame(shown, {8, 10, 5});
        QCOMPARE(fr.axis[0].top, 40);
        QCOMPARE(fr.axis[1].top, 40);
        QVERIFY(fr.axis[1].toEnd && !fr.axis[0].toEnd);
        QCOMPARE(fr.axis[1].lastStart(), 36);
        QCOMPARE(fr.axis[2].top, 20);
        QCOMPARE(fr.axis[0].toFile(2.5), 18);
        QCOMPARE(fr.axis[2].toFile(5.0), 20); // 3 + 20 clamped to the region's end
        const VolumeRegion r = ui::regionFromBox(fr, {30, 39, 0}, {10, 40, 100}, 2);
        QCOMPARE(r.min, glm::ivec3(10, 36, 3)); // y start clamped to the last block's start
        QCOMPARE(r.max, glm::ivec3(30, -1, 20)); // y end at top on an axis to the end: −1
        QCOMPARE(ui::regionResultSize(fr, r), (VolumeSize{10, 2, 9}));
        QCOMPARE(ui::regionBytes({10, 2, 9}, 5, true), std::uint64_t(180 * (20 + 8 + 1)));

        // The projection: 2×1×3 voxels, two channels; the mask's 1 is background.
        Volume v({2, 1, 3}, 2, {/*z0*/ 1, 10, 5, 50, /*z1*/ 9, 90, 2, 20, /*z2*/ 4, 40, 3, 30});
        v.setMask({0, 0, 1, 0, 0, 1}); // (0,0,1) and (1,0,2) are background
        QCOMPARE(ui::projectMax(v, 0, 0, 3), (std::vector<float>{4, 5}));   // 9 is background
        QCOMPARE(ui::projectMax(v, 1, 0, 3), (std::vector<float>{40, 50})); // 30 is background
        QCOMPARE(ui::projectMax(v, 0, 1, 2), (std::vector<float>{1, 2}));   // x 0: none but background → min 1
        QCOMPARE(ui::projectMax(v, 0, 2, 3), (std::vector<float>{4, 1}));
    }
};

MVR_UI_TEST(RegionOfInterestTest);
#include "RegionOfInterestTest.moc"
