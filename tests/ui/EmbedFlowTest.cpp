// File ▸ Open data… without an embedding: "Compute an embedding with mvr-embed" (run under
// xvfb-run). A fake mvr-embed (a shell script written here, so no Python venv is needed) prints
// `progress <done>/<total> <stage>` lines like mvr-embed --progress-lines and writes a phantom's
// files as the result: the flow ends with the scene opened, the bar having shown intermediate
// values and the options on the command line; Cancel kills the process and leaves no scene and no
// scratch folder; a failure shows the log's tail; a missing mvr-embed names how to install it and
// the lookup order holds. The real mvr-embed of the source tree's venv (cmake/setup-venv.sh) runs
// once on an 8³ phantom when that venv exists; without it the test says SKIP (CTest: skipped).
// glad (through the render headers) must come before Qt's GL headers.
#include "StudioTestUtil.h"

#include "EmbedDialog.h"
#include "MainWindow.h"
#include "UiTestUtil.h"

#include "core/Phantom.h"
#include "core/io/VolumeIO.h"
#include "ui/SceneDocument.h"

#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>
#include <filesystem>
#include <set>

#include <sys/types.h>

using namespace mvr;
using mvr::studio::EmbedDialog;
using mvr::studio::EmbedOptions;
using mvr::studio::EmbedRunner;
using mvr::studio::MainWindow;

namespace {

// Behaviour by $FAKE_EMBED_MODE: ok (progress, then the files of $FAKE_EMBED_SRC into --out-dir),
// hang (progress, a half-written file, then waits), fail (a log line on stderr, exit 2). Records its
// arguments in $FAKE_EMBED_LOG.args and its pid in $FAKE_EMBED_LOG.pid.
const char* kFakeScript = R"SH(#!/bin/sh
out=""; prev=""
for a in "$@"; do [ "$prev" = "--out-dir" ] && out="$a"; prev="$a"; done
echo "$@" > "$FAKE_EMBED_LOG.args"
echo $$ > "$FAKE_EMBED_LOG.pid"
echo "fake mvr-embed: reading $1" >&2
case "$FAKE_EMBED_MODE" in
fail)
  echo "mvr-embed: error: $1: data: expected at least 5 distinct non-background value vectors to embed, found 1" >&2
  exit 2 ;;
hang)
  for i in 0 10 20 30; do echo "progress $i/100 t-SNE fit (step $i)"; sleep 0.05; done
  echo "half" > "$out/embedding.npy.part"
  exec sleep 60 ;;
esac
for i in 0 5 10 25 40 55 70 80 90 95; do echo "progress $i/100 t-SNE fit (step $i)"; sleep 0.05; done
cp "$FAKE_EMBED_SRC"/* "$out"/
echo "progress 100/100 done"
)SH";

struct Fixture {
    QTemporaryDir dir;
    QString volume, mask, src, fake;
    Fixture() {
        if (!dir.isValid()) qFatal("temporary folder");
        PhantomParams p;
        p.size = 8;
        p.dims = 4;
        const Phantom ph = makePhantom(p);
        src = dir.filePath(QStringLiteral("src"));
        writePhantomFiles(ph, src.toStdString()); // volume.nrrd, embedding.npy, mask.npy, scene.json
        volume = dir.filePath(QStringLiteral("v.nii"));
        io::writeVolume(ph.volume, volume.toStdString());
        mask = QDir(src).filePath(QStringLiteral("mask.npy"));
        fake = dir.filePath(QStringLiteral("bin/mvr-embed"));
        QDir().mkpath(dir.filePath(QStringLiteral("bin")));
        QFile f(fake);
        if (!f.open(QIODevice::WriteOnly) || f.write(kFakeScript) < 0) qFatal("cannot write the fake mvr-embed");
        f.close();
        f.setPermissions(QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner);
        qputenv("MVR_EMBED", fake.toLocal8Bit());
        qputenv("FAKE_EMBED_SRC", src.toLocal8Bit());
        qputenv("FAKE_EMBED_LOG", dir.filePath(QStringLiteral("fake")).toLocal8Bit());
    }
    ~Fixture() {
        qunsetenv("MVR_EMBED");
        qunsetenv("FAKE_EMBED_MODE");
    }
    QString out() const { return dir.filePath(QStringLiteral("out/emb")); }
    QString read(const char* suffix) const {
        QFile f(dir.filePath(QStringLiteral("fake") + QLatin1String(suffix)));
        return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()).trimmed() : QString();
    }
};

std::unique_ptr<MainWindow> window() {
    auto w = std::make_unique<MainWindow>();
    w->setDialogsEnabled(false);
    w->resize(1000, 700);
    w->show();
    if (!QTest::qWaitForWindowExposed(w.get())) qFatal("window not exposed");
    return w;
}

// Every file under `dir` (recursive, hidden ones too), relative.
QStringList filesUnder(const QString& dir) {
    QStringList out;
    QDirIterator it(dir, QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot, QDirIterator::Subdirectories);
    while (it.hasNext()) out << QDir(dir).relativeFilePath(it.next());
    out.sort();
    return out;
}

bool processAlive(qint64 pid) { return pid > 0 && ::kill(pid_t(pid), 0) == 0; }

} // namespace

class EmbedFlowTest : public QObject {
    Q_OBJECT
private slots:
    void fakeRunOpensTheScene() {
        Fixture fx;
        qputenv("FAKE_EMBED_MODE", "ok");
        auto w = window();
        EmbedDialog* d = w->computeEmbedding(fx.volume);
        QVERIFY2(d, qPrintable(w->lastError()));
        QPointer<EmbedDialog> guard(d);
        std::set<int> values;
        connect(d->progressBar(), &QProgressBar::valueChanged, d, [&values](int v) { values.insert(v); });
        QStringList stages;
        connect(d->runner(), &EmbedRunner::progressChanged, d, [&stages](int, int, const QString& s) { stages << s; });
        EmbedOptions o;
        o.method = QStringLiteral("umap");
        o.maxPoints = 123;
        o.seed = 7;
        d->setOptions(o);
        d->setOutputFolder(fx.out());
        const QString before = w->document()->filePath();
        QVERIFY2(d->start(), qPrintable(d->runner()->errorText()));
        // start() returns at once: the process runs while the GUI thread goes on.
        QVERIFY(d->runner()->isRunning());
        const QString scene = QDir(fx.out()).filePath(QStringLiteral("scene.json"));
        QTRY_COMPARE_WITH_TIMEOUT(w->document()->filePath(), scene, 30000);
        QVERIFY(before.isEmpty());
        QVERIFY(w->document()->hasData());
        QCOMPARE(w->document()->scene().embedding->size(), std::int64_t(8 * 8 * 8));
        std::vector<int> mid;
        for (int v : values)
            if (v > 0 && v < 100) mid.push_back(v);
        qInfo("progress bar values: %d intermediate (of %d distinct), stages seen %lld", int(mid.size()),
              int(values.size()), qlonglong(stages.size()));
        QVERIFY2(mid.size() >= 5, "the bar did not show the intermediate progress");
        QVERIFY(stages.contains(QStringLiteral("t-SNE fit (step 40)")));
        const QString args = fx.read(".args");
        for (const char* want : {"--method umap", "--max-points 123", "--seed 7", "--progress-lines", "--out-dir"})
            QVERIFY2(args.contains(QLatin1String(want)), qPrintable(args));
        QVERIFY2(args.startsWith(QFileInfo(fx.volume).absoluteFilePath()), qPrintable(args));
        // The result sits in the output folder; no scratch folder is left beside it.
        QCOMPARE(QDir(fx.dir.filePath(QStringLiteral("out"))).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
                 QStringList{QStringLiteral("emb")});
        QTRY_VERIFY(guard.isNull()); // the dialog closed itself (WA_DeleteOnClose)
    }

    void cancelKillsItAndLeavesNoScene() {
        Fixture fx;
        qputenv("FAKE_EMBED_MODE", "hang");
        auto w = window();
        EmbedDialog* d = w->computeEmbedding(fx.volume, fx.mask);
        QVERIFY2(d, qPrintable(w->lastError()));
        d->setOutputFolder(fx.out());
        QVERIFY(d->start());
        const QString scratch = d->runner()->scratchPath();
        QVERIFY(!scratch.isEmpty());
        QTRY_VERIFY_WITH_TIMEOUT(QFileInfo::exists(QDir(scratch).filePath(QStringLiteral("embedding.npy.part"))), 20000);
        QCOMPARE(d->progressBar()->value(), 30);
        const qint64 pid = fx.read(".pid").toLongLong();
        QVERIFY(processAlive(pid));
        QVERIFY(fx.read(".args").contains(QStringLiteral("--mask ") + QFileInfo(fx.mask).absoluteFilePath()));
        QSignalSpy done(d->runner(), &EmbedRunner::finished);
        QTest::mouseClick(d->cancelButton(), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 10000);
        QCOMPARE(done.at(0).at(0).value<EmbedRunner::Outcome>(), EmbedRunner::Outcome::Cancelled);
        QVERIFY(!d->runner()->isRunning());
        QTRY_VERIFY2_WITH_TIMEOUT(!processAlive(pid), "the cancelled mvr-embed still runs", 5000);
        QVERIFY2(!QFileInfo::exists(scratch), qPrintable(scratch));
        QVERIFY(!QFileInfo::exists(fx.out()));
        const QStringList left = filesUnder(fx.dir.filePath(QStringLiteral("out")));
        QVERIFY2(left.isEmpty(), qPrintable(left.join(QLatin1Char(' '))));
        QVERIFY(!w->document()->hasData());
        QVERIFY(d->isVisible());
        QVERIFY2(d->stageLabel()->text().contains(QStringLiteral("Cancelled")), qPrintable(d->stageLabel()->text()));
        d->close();
    }

    void failureShowsTheLogTail() {
        Fixture fx;
        qputenv("FAKE_EMBED_MODE", "fail");
        auto w = window();
        EmbedDialog* d = w->computeEmbedding(fx.volume);
        QVERIFY(d);
        d->setOutputFolder(fx.out());
        QSignalSpy done(d->runner(), &EmbedRunner::finished);
        QVERIFY(d->start());
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 20000);
        QCOMPARE(done.at(0).at(0).value<EmbedRunner::Outcome>(), EmbedRunner::Outcome::Failed);
        const QString shown = d->errorView()->toPlainText();
        QVERIFY(d->errorView()->isVisible());
        QVERIFY2(shown.contains(QStringLiteral("exit code 2")) && shown.contains(QStringLiteral("fake mvr-embed: reading")) &&
                     shown.contains(QStringLiteral("at least 5 distinct")),
                 qPrintable(shown));
        QVERIFY2(w->lastError().contains(QStringLiteral("at least 5 distinct")), qPrintable(w->lastError()));
        QVERIFY(!QFileInfo::exists(fx.out()));
        QVERIFY(filesUnder(fx.dir.filePath(QStringLiteral("out"))).isEmpty());
        QVERIFY(!w->document()->hasData());
        // Refused before anything runs: a volume mvr-embed cannot read, an output folder with files.
        QVERIFY(!d->runner()->start(fx.fake, QDir(fx.src).filePath(QStringLiteral("volume.nrrd")), {}, fx.out(), {}));
        QVERIFY2(d->runner()->errorText().contains(QStringLiteral("volume.nrrd: volume: mvr-embed reads NIfTI")),
                 qPrintable(d->runner()->errorText()));
        QVERIFY(!d->runner()->start(fx.fake, fx.volume, {}, fx.src, {}));
        QVERIFY2(d->runner()->errorText().contains(QStringLiteral("expected a new or empty folder")),
                 qPrintable(d->runner()->errorText()));
        QCOMPARE(filesUnder(fx.src).size(), 5); // untouched
        d->close();
    }

    void missingProgramSaysHowToInstall() {
        Fixture fx;
        QTemporaryDir empty;
        const QStringList builtIn = EmbedRunner::builtInFolders();
        const QByteArray path = qgetenv("PATH");
        qunsetenv("MVR_EMBED");
        EmbedRunner::setBuiltInFolders({empty.path()});
        qputenv("PATH", empty.path().toLocal8Bit());
        auto w = window();
        EmbedDialog* d = w->computeEmbedding(fx.volume);
        const QString missing = w->lastError();
        // The lookup order: a built-in folder before PATH; $MVR_EMBED before both.
        QTemporaryDir a, b;
        for (const QTemporaryDir* t : {&a, &b}) {
            QFile::copy(fx.fake, t->filePath(QStringLiteral("mvr-embed")));
            QFile(t->filePath(QStringLiteral("mvr-embed"))).setPermissions(QFile::ReadOwner | QFile::ExeOwner);
        }
        qputenv("PATH", b.path().toLocal8Bit());
        const QString fromPath = EmbedRunner::locate().program;
        EmbedRunner::setBuiltInFolders({empty.path(), a.path()});
        const QString fromBuiltIn = EmbedRunner::locate().program;
        qputenv("MVR_EMBED", fx.fake.toLocal8Bit());
        const QString fromEnv = EmbedRunner::locate().program;
        qputenv("MVR_EMBED", empty.filePath(QStringLiteral("nope")).toLocal8Bit());
        const auto badEnv = EmbedRunner::locate();
        EmbedRunner::setBuiltInFolders(builtIn);
        qputenv("PATH", path);
        QVERIFY2(!d, "a dialog opened without mvr-embed");
        for (const char* want : {"mvr-embed (datasets-scripts) was not found", "bash cmake/setup-venv.sh",
                                 "pip install ./datasets-scripts", "set MVR_EMBED"})
            QVERIFY2(missing.contains(QLatin1String(want)), qPrintable(missing));
        QVERIFY2(missing.contains(QDir(empty.path()).filePath(QStringLiteral("mvr-embed"))), qPrintable(missing));
        QCOMPARE(fromPath, b.filePath(QStringLiteral("mvr-embed")));
        QCOMPARE(fromBuiltIn, a.filePath(QStringLiteral("mvr-embed")));
        QCOMPARE(fromEnv, fx.fake);
        QVERIFY(badEnv.program.isEmpty());
        QVERIFY2(badEnv.error.contains(QStringLiteral("MVR_EMBED is set to")) && badEnv.error.contains(QStringLiteral("nope")),
                 qPrintable(badEnv.error));
        // The default built-in folders: next to the executable, then this source tree's venv.
        QCOMPARE(builtIn.value(0), QCoreApplication::applicationDirPath());
        QCOMPARE(builtIn.value(1), QStringLiteral(MVR_SOURCE_DIR "/datasets-scripts/.venv/bin"));
    }

    void realMvrEmbedOnATinyPhantom() {
        const QString real = QStringLiteral(MVR_SOURCE_DIR "/datasets-scripts/.venv/bin/mvr-embed");
        if (!QFileInfo(real).isExecutable())
            QSKIP(qPrintable(QStringLiteral("SKIP: %1 is missing (no datasets-scripts venv; run bash "
                                            "cmake/setup-venv.sh to run this test)")
                                 .arg(real)));
        Fixture fx;
        qputenv("MVR_EMBED", real.toLocal8Bit());
        auto w = window();
        EmbedDialog* d = w->computeEmbedding(fx.volume, fx.mask);
        QVERIFY2(d, qPrintable(w->lastError()));
        std::set<int> values;
        connect(d->progressBar(), &QProgressBar::valueChanged, d, [&values](int v) { values.insert(v); });
        d->setOutputFolder(fx.out());
        // The dialog deletes itself once it has opened the scene: what it ended with is kept here.
        int outcome = -1;
        QString error;
        EmbedRunner* runner = d->runner();
        connect(runner, &EmbedRunner::finished, this, [&outcome, &error, runner](EmbedRunner::Outcome o) {
            outcome = int(o);
            error = runner->errorText();
        });
        QVERIFY(d->start());
        QTRY_VERIFY_WITH_TIMEOUT(outcome >= 0, 240000);
        QVERIFY2(outcome == int(EmbedRunner::Outcome::Succeeded), qPrintable(error));
        const QString scene = QDir(fx.out()).filePath(QStringLiteral("scene.json"));
        QTRY_COMPARE_WITH_TIMEOUT(w->document()->filePath(), scene, 10000);
        QVERIFY2(w->lastError().isEmpty(), qPrintable(w->lastError()));
        QCOMPARE(w->document()->scene().embedding->size(), std::int64_t(8 * 8 * 8));
        QVERIFY(w->document()->scene().tf.regionCount() > 0);
        int fit = 0;
        for (int v : values) fit += v > 10 && v < 80;
        qInfo("real mvr-embed: %d distinct bar values, %d inside the fit", int(values.size()), fit);
        QVERIFY2(fit >= 3, "no t-SNE progress reached the bar");
    }
};

MVR_UI_TEST(EmbedFlowTest);
#include "EmbedFlowTest.moc"
