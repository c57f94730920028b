#include "EmbedRunner.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>

#include <cstring>

namespace mvr::studio {

namespace {

const QString kProgram = QStringLiteral("mvr-embed");
constexpr qsizetype kLogBytes = 16 * 1024;
constexpr int kTailLines = 40;

QStringList& builtIn() {
    static QStringList dirs = [] {
        QStringList d;
        d << QCoreApplication::applicationDirPath();
#ifdef MVR_EMBED_VENV_BIN
        d << QStringLiteral(MVR_EMBED_VENV_BIN);
#endif
        return d;
    }();
    return dirs;
}

bool isExecutableFile(const QString& path) {
    const QFileInfo f(path);
    return f.isFile() && f.isExecutable();
}

bool isNifti(const QString& path) {
    const QString p = path.toLower();
    return p.endsWith(QLatin1String(".nii")) || p.endsWith(QLatin1String(".nii.gz"));
}

} // namespace

QString EmbedRunner::installHint() {
    return QObject::tr("To install it, run `bash cmake/setup-venv.sh` in the mvr source folder (it creates "
                       "datasets-scripts/.venv/bin/mvr-embed, which mvr-studio finds when it runs from that "
                       "source tree's build), or `pip install ./datasets-scripts` into a Python environment "
                       "whose bin folder is on PATH, or set MVR_EMBED to the path of mvr-embed.");
}

void EmbedRunner::setBuiltInFolders(const QStringList& dirs) { builtIn() = dirs; }
QStringList EmbedRunner::builtInFolders() { return builtIn(); }

EmbedLocation EmbedRunner::locate() {
    EmbedLocation loc;
    const QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    if (env.contains(QStringLiteral("MVR_EMBED"))) {
        const QString p = env.value(QStringLiteral("MVR_EMBED"));
        loc.tried << QStringLiteral("$MVR_EMBED = %1").arg(p);
        if (isExecutableFile(p)) {
            loc.program = QFileInfo(p).absoluteFilePath();
            return loc;
        }
        loc.error = QObject::tr("MVR_EMBED is set to \"%1\", which is not an executable file (expected the path "
                                "of mvr-embed; unset MVR_EMBED to search the usual places).\n\n%2")
                        .arg(p, installHint());
        return loc;
    }
    for (const QString& dir : builtIn()) {
        const QString p = QDir(dir).filePath(kProgram);
        loc.tried << p;
        if (isExecutableFile(p)) {
            loc.program = QFileInfo(p).absoluteFilePath();
            return loc;
        }
    }
    loc.tried << QStringLiteral("PATH = %1").arg(env.value(QStringLiteral("PATH")));
    const QString onPath = QStandardPaths::findExecutable(kProgram);
    if (!onPath.isEmpty()) {
        loc.program = onPath;
        return loc;
    }
    loc.error = QObject::tr("mvr-embed (datasets-scripts) was not found. Looked at, in order:\n  %1\n\n%2")
                    .arg(loc.tried.join(QStringLiteral("\n  ")), installHint());
    return loc;
}

QString EmbedRunner::defaultOutputFolder(const QString& volume, const EmbedOptions& o) {
    const QFileInfo f(volume);
    QString stem = f.fileName();
    for (const char* ext : {".nii.gz", ".nii"})
        if (stem.toLower().endsWith(QLatin1String(ext))) stem.chop(qsizetype(std::strlen(ext)));
    if (stem.isEmpty()) stem = QStringLiteral("volume");
    return QDir(f.absolutePath()).filePath(QStringLiteral("%1-%2-seed%3").arg(stem, o.method).arg(o.seed));
}

EmbedRunner::EmbedRunner(QObject* parent) : QObject(parent) {}

EmbedRunner::~EmbedRunner() {
    if (proc_) {
        disconnect(proc_, nullptr, this, nullptr);
        if (proc_->state() != QProcess::NotRunning) {
            proc_->kill();
            proc_->waitForFinished(5000);
        }
    }
    removeScratch();
}

bool EmbedRunner::isRunning() const { return proc_ && proc_->state() != QProcess::NotRunning; }

bool EmbedRunner::start(const QString& program, const QString& volume, const QString& mask, const QString& outDir,
                        const EmbedOptions& o) {
    error_.clear();
    scene_.clear();
    if (isRunning()) return fail(tr("mvr-embed is already running"));
    if (program.isEmpty() || !isExecutableFile(program))
        return fail(tr("mvr-embed: \"%1\" is not an executable file.\n\n%2").arg(program, installHint()));
    if (o.method != QLatin1String("tsne") && o.method != QLatin1String("umap"))
        return fail(tr("method: expected tsne or umap, found \"%1\"").arg(o.method));
    if (o.maxPoints < 10) return fail(tr("subsample size (--max-points): expected at least 10, found %1").arg(o.maxPoints));
    if (o.seed < 0) return fail(tr("seed: expected an integer >= 0, found %1").arg(o.seed));
    if (!QFileInfo(volume).isFile()) return fail(tr("%1: volume: expected an existing file").arg(volume));
    if (!isNifti(volume))
        return fail(tr("%1: volume: mvr-embed reads NIfTI volumes (.nii, .nii.gz); convert it first with "
                       "mvr-convert or mvr-prepare (datasets-scripts/README.md)")
                        .arg(volume)),
               false;
    if (!mask.isEmpty() && !QFileInfo(mask).isFile()) return fail(tr("%1: mask: expected an existing file").arg(mask));
    if (!mask.isEmpty() && !mask.toLower().endsWith(QLatin1String(".npy")))
        return fail(tr("%1: mask: mvr-embed reads a .npy mask (1 = background)").arg(mask));
    const QFileInfo out(outDir);
    if (outDir.trimmed().isEmpty()) return fail(tr("output folder: expected a folder name"));
    if (out.exists() && !(out.isDir() && QDir(outDir).isEmpty(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden)))
        return fail(tr("%1: output folder: expected a new or empty folder (it would hold embedding.npy and "
                       "scene.json), found %2")
                        .arg(outDir, out.isDir() ? tr("a folder with files in it") : tr("a file")));
    const QString parentDir = out.absolutePath();
    if (!QDir().mkpath(parentDir))
        return fail(tr("%1: output folder: cannot create its parent folder %2").arg(outDir, parentDir));
    // The scratch folder sits beside the output folder (same file system: the final rename is atomic).
    scratchDir_ = std::make_unique<QTemporaryDir>(QDir(parentDir).filePath(QStringLiteral(".%1.partial-XXXXXX").arg(out.fileName())));
    if (!scratchDir_->isValid()) {
        const QString why = scratchDir_->errorString();
        scratchDir_.reset();
        return fail(tr("%1: output folder: cannot create a scratch folder in %2 (%3)").arg(outDir, parentDir, why));
    }
    scratch_ = scratchDir_->path();
    outDir_ = out.absoluteFilePath();
    cancelled_ = false;
    done_ = 0;
    total_ = 0;
    stage_ = tr("starting mvr-embed");
    stdoutBuf_.clear();
    log_.clear();
    args_ = QStringList{QFileInfo(volume).absoluteFilePath(), QStringLiteral("--out-dir"), scratch_,
                        QStringLiteral("--method"), o.method, QStringLiteral("--max-points"), QString::number(o.maxPoints),
                        QStringLiteral("--seed"), QString::number(o.seed), QStringLiteral("--progress-lines")};
    if (!mask.isEmpty()) args_ << QStringLiteral("--mask") << QFileInfo(mask).absoluteFilePath();

    delete proc_;
    proc_ = new QProcess(this);
    proc_->setProgram(program);
    proc_->setArguments(args_);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("PYTHONUNBUFFERED"), QStringLiteral("1"));
    env.insert(QStringLiteral("MPLBACKEND"), QStringLiteral("Agg"));
    proc_->setProcessEnvironment(env);
    proc_->setWorkingDirectory(parentDir);
    connect(proc_, &QProcess::readyReadStandardOutput, this, &EmbedRunner::readStdout);
    connect(proc_, &QProcess::readyReadStandardError, this, &EmbedRunner::readStderr);
    connect(proc_, &QProcess::finished, this, &EmbedRunner::onFinished);
    connect(proc_, &QProcess::errorOccurred, this, [this](QProcess::ProcessError e) {
        if (e != QProcess::FailedToStart) return; // the others end in finished()
        removeScratch();
        fail(tr("mvr-embed could not be started (%1): %2").arg(proc_->program(), proc_->errorString()));
        emit finished(Outcome::Failed);
    });
    emit progressChanged(done_, total_, stage_);
    proc_->start();
    return true;
}

void EmbedRunner::cancel() {
    if (!isRunning()) return;
    cancelled_ = true;
    stage_ = tr("cancelling");
    proc_->kill(); // finished() follows: the scratch folder is removed there
}

void EmbedRunner::readStdout() {
    static const QRegularExpression line(QStringLiteral("^progress (\\d+)/(\\d+) ?(.*)$"));
    stdoutBuf_ += proc_->readAllStandardOutput();
    qsizetype nl;
    while ((nl = stdoutBuf_.indexOf('\n')) >= 0) {
        const QString text = QString::fromUtf8(stdoutBuf_.left(nl)).trimmed();
        stdoutBuf_.remove(0, nl + 1);
        const QRegularExpressionMatch m = line.match(text);
        if (!m.hasMatch()) {
            appendLog(text.toUtf8() + '\n'); // not ours: part of the log a failure shows
            continue;
        }
        const int d = m.captured(1).toInt(), t = m.captured(2).toInt();
        if (t <= 0 || d < 0 || d > t) continue;
        done_ = d;
        total_ = t;
        stage_ = m.captured(3).trimmed();
        emit progressChanged(done_, total_, stage_);
    }
}

void EmbedRunner::readStderr() { appendLog(proc_->readAllStandardError()); }

void EmbedRunner::appendLog(const QByteArray& bytes) {
    log_ += bytes;
    if (log_.size() > kLogBytes) log_.remove(0, log_.size() - kLogBytes);
}

QString EmbedRunner::outputTail() const {
    QStringList lines = QString::fromUtf8(log_).split(QLatin1Char('\n'));
    while (!lines.isEmpty() && lines.back().trimmed().isEmpty()) lines.removeLast();
    if (lines.size() > kTailLines) lines = lines.mid(lines.size() - kTailLines);
    return lines.join(QLatin1Char('\n'));
}

void EmbedRunner::onFinished(int code, QProcess::ExitStatus status) {
    readStdout();
    readStderr();
    if (cancelled_) {
        removeScratch();
        stage_ = tr("cancelled");
        emit finished(Outcome::Cancelled);
        return;
    }
    const QString sceneInScratch = QDir(scratch_).filePath(QStringLiteral("scene.json"));
    if (status != QProcess::NormalExit || code != 0) {
        removeScratch();
        const QString how = status != QProcess::NormalExit ? tr("mvr-embed stopped (crashed or killed)")
                                                           : tr("mvr-embed failed with exit code %1").arg(code);
        const QString tail = outputTail();
        fail(tail.isEmpty() ? how : how + QStringLiteral(":\n") + tail);
        emit finished(Outcome::Failed);
        return;
    }
    if (!QFileInfo(sceneInScratch).isFile()) {
        removeScratch();
        fail(tr("mvr-embed exited without writing scene.json (expected in its --out-dir)") +
             (outputTail().isEmpty() ? QString() : QStringLiteral(":\n") + outputTail()));
        emit finished(Outcome::Failed);
        return;
    }
    // An empty output folder (checked at start) is replaced; anything else appeared meanwhile.
    QDir().rmdir(outDir_);
    if (!QDir().rename(scratch_, outDir_)) {
        removeScratch();
        fail(tr("%1: output folder: cannot move mvr-embed's result there (did the folder appear meanwhile?)").arg(outDir_));
        emit finished(Outcome::Failed);
        return;
    }
    scratchDir_->setAutoRemove(false);
    scratchDir_.reset();
    scratch_.clear();
    scene_ = QDir(outDir_).filePath(QStringLiteral("scene.json"));
    emit finished(Outcome::Succeeded);
}

bool EmbedRunner::fail(const QString& why) {
    error_ = why;
    return false;
}

void EmbedRunner::removeScratch() {
    if (scratchDir_) scratchDir_->remove(); // recursive; also what a killed mvr-embed left half-written
    scratchDir_.reset();
    scratch_.clear();
}

} // namespace mvr::studio
