#pragma once
// Runs mvr-embed (datasets-scripts, `mvr_datasets/cli.py`) for mvr-studio's "Compute an
// embedding": finds the program, runs it in a QProcess into a scratch folder beside the chosen
// output folder, parses its `progress <done>/<total> <stage>` lines (mvr-embed --progress-lines)
// and on success renames the scratch folder to the output folder. Cancel kills the process; Cancel
// or a failure removes the scratch folder, so no half-written scene is ever left. Nothing blocks
// the GUI thread: the process runs on its own and reports through signals.
#include <QObject>
#include <QProcess>
#include <QString>
#include <QStringList>

#include <memory>

class QTemporaryDir;

namespace mvr::studio {

struct EmbedOptions {
    QString method = QStringLiteral("tsne"); // --method: tsne | umap
    int maxPoints = 20000;                   // --max-points: fit at most this many unique voxels, place the rest
    int seed = 0;                            // --seed
};

struct EmbedLocation {
    QString program;   // empty when not found
    QString error;     // why not, and how to install it
    QStringList tried; // what was looked at, in order
};

class EmbedRunner : public QObject {
    Q_OBJECT
public:
    enum class Outcome { Succeeded, Failed, Cancelled };

    // The lookup order: $MVR_EMBED (when set it must be an executable file; nothing else is
    // tried), mvr-embed next to the running executable, the source tree's venv
    // (datasets-scripts/.venv/bin/mvr-embed, made by cmake/setup-venv.sh), then PATH.
    static EmbedLocation locate();
    // How to install mvr-embed (named in locate()'s error).
    static QString installHint();
    // Tests: the folders looked at between $MVR_EMBED and PATH (default: next to the executable,
    // the source tree's venv).
    static void setBuiltInFolders(const QStringList& dirs);
    static QStringList builtInFolders();
    // The output folder offered for a volume: <its folder>/<its stem>-<method>-seed<seed>.
    static QString defaultOutputFolder(const QString& volume, const EmbedOptions& o);

    explicit EmbedRunner(QObject* parent = nullptr);
    ~EmbedRunner() override; // a running process is killed and its scratch folder removed

    // Starts mvr-embed on `volume` (NIfTI, what mvr-embed reads) with an optional .npy `mask`,
    // writing `outDir`/embedding.npy and `outDir`/scene.json. Returns false with errorText()
    // when it cannot start: a bad option, a volume that is not NIfTI, an output folder that holds
    // files, a parent folder that cannot be written.
    bool start(const QString& program, const QString& volume, const QString& mask, const QString& outDir,
               const EmbedOptions& o);
    void cancel();
    bool isRunning() const;

    QStringList arguments() const { return args_; }
    QString scenePath() const { return scene_; }     // after Succeeded: outDir/scene.json
    QString scratchPath() const { return scratch_; } // while running
    QString errorText() const { return error_; }
    QString outputTail() const; // the last lines mvr-embed wrote (its log on stderr), at most ~40
    int done() const { return done_; }
    int total() const { return total_; }
    QString stage() const { return stage_; }

signals:
    void progressChanged(int done, int total, const QString& stage);
    void finished(mvr::studio::EmbedRunner::Outcome outcome);

private:
    void readStdout();
    void readStderr();
    void appendLog(const QByteArray& bytes);
    void onFinished(int code, QProcess::ExitStatus status);
    bool fail(const QString& why); // sets errorText(); false
    void removeScratch();

    QProcess* proc_ = nullptr;
    std::unique_ptr<QTemporaryDir> scratchDir_;
    QString scratch_, outDir_, scene_, error_;
    QStringList args_;
    QByteArray stdoutBuf_, log_;
    int done_ = 0, total_ = 0;
    QString stage_;
    bool cancelled_ = false;
};

} // namespace mvr::studio
