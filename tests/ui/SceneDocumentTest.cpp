// SceneDocument: undo/redo of TF edits, merging, dirty flag, and saving/reopening the user's
// work (docs/decisions.md D21) — for generated data (written next to the scene) and for file-backed data.
#include "UiTestUtil.h"

#include "core/Error.h"
#include "ui/SceneDocument.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace mvr;
using mvr::ui::SceneDocument;

class SceneDocumentTest : public QObject {
    Q_OBJECT
private slots:
    void loadingSetsTrackballCameraAndIsClean() {
        SceneDocument doc;
        QSignalSpy data(&doc, &SceneDocument::dataChanged);
        doc.setScene(uitest::phantomScene(16));
        QCOMPARE(data.count(), 1);
        QVERIFY(doc.scene().camera.has_value());
        // The default framing on load (docs/decisions.md K1), square until a view refits it.
        QVERIFY(*doc.scene().camera == Camera::framing(*doc.scene().volume));
        QVERIFY(doc.cameraIsFraming());
        // A view's refit to its aspect changes nothing the user made: still clean, still framing.
        QSignalSpy cam(&doc, &SceneDocument::cameraChanged);
        doc.setFramingCamera(Camera::framing(*doc.scene().volume, 2.0));
        QCOMPARE(cam.count(), 1);
        QVERIFY(*doc.scene().camera == Camera::framing(*doc.scene().volume, 2.0));
        QVERIFY(doc.cameraIsFraming() && !doc.isDirty());
        // A user's camera ends the framing: later refits are ignored.
        Camera mine = *doc.scene().camera;
        mine.eye += glm::dvec3(1.0, 0.0, 0.0);
        doc.setCamera(mine);
        QVERIFY(!doc.cameraIsFraming() && doc.isDirty());
        doc.setFramingCamera(Camera::framing(*doc.scene().volume, 0.5));
        QVERIFY(*doc.scene().camera == mine);
        doc.setScene(uitest::phantomScene(16)); // a new scene is framed again, clean
        QVERIFY(doc.cameraIsFraming() && !doc.isDirty());
        QVERIFY(!doc.undoStack()->canUndo());
    }

    void editsUndoRedoExactly() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(16));
        const TransferFunction t0 = doc.tf();
        QSignalSpy tfSpy(&doc, &SceneDocument::tfChanged);
        QVERIFY(doc.editTf("recolour", [](TransferFunction& tf) { tf.setRegionColor(0, {0.1f, 0.2f, 0.3f, 0.4f}); }));
        const TransferFunction t1 = doc.tf();
        QVERIFY(doc.editTf("delete", [](TransferFunction& tf) { tf.removeRegion(1); }));
        const TransferFunction t2 = doc.tf();
        QCOMPARE(t2.regionCount(), t0.regionCount() - 1);
        QCOMPARE(tfSpy.count(), 2);
        QVERIFY(doc.isDirty());
        doc.undoStack()->undo();
        QVERIFY(doc.tf() == t1);
        doc.undoStack()->undo();
        QVERIFY(doc.tf() == t0);
        QVERIFY(!doc.isDirty()); // back at the clean state
        doc.undoStack()->redo();
        doc.undoStack()->redo();
        QVERIFY(doc.tf() == t2);
    }

    void failedOrNoOpEditsLeaveNoStep() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(16));
        const TransferFunction t0 = doc.tf();
        QString error;
        QVERIFY(!doc.editTf("bad", [](TransferFunction& tf) { tf.setRegionColor(0, {2.f, 0.f, 0.f, 1.f}); }, 0, &error));
        QVERIFY(error.contains("colour"));
        QVERIFY(doc.tf() == t0);
        QVERIFY(doc.editTf("same", [](TransferFunction& tf) { tf.setRegionColor(0, tf.region(0).color); }));
        QVERIFY(!doc.undoStack()->canUndo());
        QVERIFY(!doc.isDirty());
    }

    void mergedEditsAreOneStep() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(16));
        const TransferFunction t0 = doc.tf();
        for (int i = 1; i <= 5; ++i)
            doc.editTf("drag", [i](TransferFunction& tf) { tf.setRegionColor(0, {0.1f * float(i), 0.f, 0.f, 1.f}); }, 7);
        doc.endMerge();
        doc.editTf("drag", [](TransferFunction& tf) { tf.setRegionColor(0, {0.f, 1.f, 0.f, 1.f}); }, 7);
        QCOMPARE(doc.undoStack()->count(), 2);
        doc.undoStack()->undo();
        QCOMPARE(doc.tf().region(0).color, (Rgba{0.5f, 0.f, 0.f, 1.f}));
        doc.undoStack()->undo();
        QVERIFY(doc.tf() == t0);
        // A merged gesture that returns to where it started leaves no step at all.
        doc.undoStack()->clear();
        doc.editTf("drag", [](TransferFunction& tf) { tf.setRegionColor(0, {0.f, 0.f, 1.f, 1.f}); }, 8);
        doc.editTf("drag", [&](TransferFunction& tf) { tf.setRegionColor(0, t0.region(0).color); }, 8);
        QCOMPARE(doc.undoStack()->count(), 0);
    }

    void settingsAndCameraMarkDirtyAndValidate() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(16));
        QSignalSpy spy(&doc, &SceneDocument::settingsChanged);
        RenderSettings s = doc.scene().settings;
        s.stepSize = 0.25;
        doc.setSettings(s);
        QCOMPARE(spy.count(), 1);
        QVERIFY(doc.isDirty());
        s.mipDimension = 99; // D = 4
        QVERIFY_THROWS_EXCEPTION(InputError, doc.setSettings(s));
        QCOMPARE(doc.scene().settings.mipDimension, 0);
    }

    void saveGeneratedDataAndReopen() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(12));
        QVERIFY(doc.hasGeneratedData());
        doc.editTf("recolour", [](TransferFunction& tf) {
            tf.setRegionColor(2, {0.25f, 0.5f, 0.75f, 0.125f});
            AlphaGradient g;
            g.enabled = true;
            g.type = GradientType::Radial;
            g.xOffset = 0.125;
            g.rotationDeg = 30;
            tf.setRegionGradient(1, g);
            tf.setTransition(1, 2, {0.5f, 0.25f, 0.125f, 0.75f});
            tf.setGlobalAlpha({true, 0.5f});
        });
        RenderSettings s = doc.scene().settings;
        s.mode = RenderMode::MIP;
        s.mipDimension = 2;
        s.clipMin = {0.1, 0.2, 0.3};
        doc.setSettings(s);
        Camera c = *doc.scene().camera;
        c.eye += glm::dvec3(3.0, -2.0, 1.0);
        doc.setCamera(c);
        const QString path = dir.filePath("work/my scene.json");
        std::filesystem::create_directories(std::filesystem::path(dir.filePath("work").toStdString()));
        doc.save(path);
        QVERIFY(!doc.isDirty());
        QVERIFY(!doc.hasGeneratedData());
        QCOMPARE(doc.scene().files.volume, std::string("my scene.volume.nrrd"));
        QVERIFY(QFile::exists(dir.filePath("work/my scene.volume.nrrd")));
        QVERIFY(QFile::exists(dir.filePath("work/my scene.embedding.npy")));
        QVERIFY(QFile::exists(dir.filePath("work/my scene.mask.npy")));

        SceneDocument again;
        again.loadFile(path);
        QVERIFY(again.scene().tf == doc.scene().tf);
        QVERIFY(again.scene().settings == doc.scene().settings);
        QVERIFY(*again.scene().camera == c);
        QCOMPARE(again.scene().volume->values(), doc.scene().volume->values());
        QCOMPARE(again.scene().embedding->rawCopy(), doc.scene().embedding->rawCopy());
        QCOMPARE(again.scene().volume->mask(), doc.scene().volume->mask());
    }

    void saveElsewhereRebasesFileReferences() {
        QTemporaryDir dir;
        PhantomParams p;
        p.size = 10;
        p.dims = 3;
        const auto a = std::filesystem::path(dir.filePath("a").toStdString());
        writePhantom(makePhantom(p), a);
        SceneDocument doc;
        doc.loadFile(QString::fromStdString((a / "scene.json").string()));
        const auto b = std::filesystem::path(dir.filePath("b/c").toStdString());
        std::filesystem::create_directories(b);
        doc.save(QString::fromStdString((b / "copy.json").string()));
        QCOMPARE(doc.scene().files.volume, std::string("../../a/volume.nrrd"));
        QVERIFY(!std::filesystem::exists(b / "copy.volume.nrrd")); // referenced, not rewritten
        SceneDocument again;
        again.loadFile(QString::fromStdString((b / "copy.json").string()));
        QCOMPARE(again.scene().volume->values(), doc.scene().volume->values());
        QVERIFY(again.scene().tf == doc.scene().tf);
        // The index cache folder is written relative to the scene like the data files (loading
        // made it absolute; writing that back pinned a copied project to the old folder).
        RenderSettings s = again.scene().settings;
        s.fullData.indexCache = (b / "ann-cache").string();
        again.setSettings(s);
        const auto d = std::filesystem::path(dir.filePath("d").toStdString());
        std::filesystem::create_directories(d);
        again.save(QString::fromStdString((d / "moved.json").string()));
        std::ifstream in(d / "moved.json");
        const nlohmann::json j = nlohmann::json::parse(in);
        QCOMPARE(j["settings"]["full_data"]["index_cache"].get<std::string>(), std::string("../b/c/ann-cache"));
        SceneDocument third;
        third.loadFile(QString::fromStdString((d / "moved.json").string()));
        QCOMPARE(std::filesystem::weakly_canonical(third.scene().settings.fullData.indexCache),
                 std::filesystem::weakly_canonical(b / "ann-cache"));
    }

    void openDataPairAndSaveIt() {
        // File ▸ Open data…: a volume + embedding (+ mask) without a scene; Save references them.
        QTemporaryDir dir;
        PhantomParams p;
        p.size = 10;
        p.dims = 3;
        const auto a = std::filesystem::path(dir.filePath("data").toStdString());
        writePhantom(makePhantom(p), a);
        SceneDocument doc;
        doc.loadData(QString::fromStdString((a / "volume.nrrd").string()), QString::fromStdString((a / "embedding.npy").string()),
                     QString::fromStdString((a / "mask.npy").string()));
        QVERIFY(doc.hasData());
        QVERIFY(!doc.hasGeneratedData());
        QCOMPARE(doc.tf().regionCount(), 0);
        QVERIFY(doc.scene().volume->hasMask());
        QVERIFY(doc.scene().camera.has_value());
        doc.save(dir.filePath("s.json"));
        QCOMPARE(doc.scene().files.embedding, std::string("data/embedding.npy"));
        QCOMPARE(doc.scene().files.mask, std::string("data/mask.npy"));
        SceneDocument again;
        again.loadFile(dir.filePath("s.json"));
        QCOMPARE(again.scene().embedding->rawCopy(), doc.scene().embedding->rawCopy());
        // An embedding of another size is refused with both counts; the document keeps its scene.
        PhantomParams q = p;
        q.size = 8;
        const auto b = std::filesystem::path(dir.filePath("other").toStdString());
        writePhantom(makePhantom(q), b);
        bool threw = false;
        try {
            doc.loadData(QString::fromStdString((a / "volume.nrrd").string()),
                         QString::fromStdString((b / "embedding.npy").string()));
        } catch (const InputError& e) {
            threw = true;
            QVERIFY2(std::string(e.what()).find("512") != std::string::npos, e.what());
        }
        QVERIFY(threw);
        QCOMPARE(doc.scene().embedding->size(), std::int64_t(1000));
    }

    // setScene is the in-memory entry (a plugin's own data): it cross-checks like the loaders.
    void inMemorySceneIsCheckedLikeAFile() {
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(12));
        const TransferFunction before = doc.tf();
        QSignalSpy data(&doc, &SceneDocument::dataChanged);
        auto refused = [&](Scene s, const std::string& field, const std::string& text) {
            try {
                doc.setScene(std::move(s));
            } catch (const InputError& e) {
                QVERIFY2(e.field() == field, e.what());
                QVERIFY2(std::string(e.what()).find(text) != std::string::npos, e.what());
                return;
            }
            QFAIL(("accepted a scene with a bad " + field).c_str());
        };
        Scene wrongN = uitest::phantomScene(12);
        wrongN.embedding = uitest::phantomScene(8).embedding; // 512 points for 12³ = 1728 voxels
        refused(std::move(wrongN), "N", "1728");
        Scene wrongMip = uitest::phantomScene(12, 4);
        wrongMip.settings.mipDimension = 4; // D = 4
        refused(std::move(wrongMip), "settings.mip_dimension", "[0, 4)");
        QCOMPARE(data.count(), 0);
        QCOMPARE(doc.scene().embedding->size(), std::int64_t(1728));
        QVERIFY(doc.tf() == before);
        Scene lastDim = uitest::phantomScene(12, 4);
        lastDim.settings.mipDimension = 3;
        doc.setScene(std::move(lastDim));
        QCOMPARE(doc.scene().settings.mipDimension, 3);
    }

    void badFileThrowsAndChangesNothing() {
        QTemporaryDir dir;
        SceneDocument doc;
        doc.setScene(uitest::phantomScene(12));
        const TransferFunction before = doc.tf();
        const QString bad = dir.filePath("bad.json");
        std::ofstream(bad.toStdString()) << R"({"mvr_scene": 1, "volume": {"file": "missing.nrrd"}, "embedding": {"file": "e.npy"}})";
        bool threw = false;
        try {
            doc.loadFile(bad);
        } catch (const InputError& e) {
            threw = true;
            QVERIFY(std::string(e.what()).find("missing.nrrd") != std::string::npos);
        }
        QVERIFY(threw);
        QVERIFY(doc.tf() == before);
        QVERIFY(doc.hasData());
    }
};

MVR_UI_TEST(SceneDocumentTest);
#include "SceneDocumentTest.moc"
