#pragma once
// File ▸ Open data… with a volume but no embedding: "Compute an embedding with mvr-embed". The
// dialog offers what mvr-embed supports (t-SNE or UMAP, the subsample size it fits, the seed) and
// the output folder, then runs it (EmbedRunner) with a progress bar, the stage text and Cancel.
// A failure shows the error and the tail of mvr-embed's log in the dialog; success emits
// sceneReady(outDir/scene.json) and closes it. The dialog is window-modal but never blocks the
// event loop, so the main window keeps painting.
#include "EmbedRunner.h"

#include <QDialog>

class QComboBox;
class QDialogButtonBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace mvr::studio {

class EmbedDialog : public QDialog {
    Q_OBJECT
public:
    EmbedDialog(const QString& program, const QString& volume, const QString& mask, QWidget* parent = nullptr);

    EmbedOptions options() const;
    void setOptions(const EmbedOptions& o);
    QString outputFolder() const;
    void setOutputFolder(const QString& dir);

    bool start();     // the Compute button; false (the reason shown in the dialog) if it cannot start
    void cancelRun(); // the Cancel button while it runs

    EmbedRunner* runner() const { return runner_; }
    QProgressBar* progressBar() const { return bar_; }
    QLabel* stageLabel() const { return stage_; }
    QPlainTextEdit* errorView() const { return errors_; }
    QPushButton* computeButton() const { return compute_; }
    QPushButton* cancelButton() const { return cancel_; }

signals:
    void sceneReady(const QString& scenePath);
    void failed(const QString& message);

protected:
    void reject() override; // Esc / close while running cancels the run first

private:
    void onProgress(int done, int total, const QString& stage);
    void onFinished(EmbedRunner::Outcome outcome);
    void setRunning(bool on);
    void showError(const QString& message);
    void refreshDefaultOutput();

    QString program_, volume_, mask_;
    EmbedRunner* runner_ = nullptr;
    QComboBox* method_ = nullptr;
    QSpinBox* maxPoints_ = nullptr;
    QSpinBox* seed_ = nullptr;
    QLineEdit* output_ = nullptr;
    QProgressBar* bar_ = nullptr;
    QLabel* stage_ = nullptr;
    QPlainTextEdit* errors_ = nullptr;
    QPushButton* compute_ = nullptr;
    QPushButton* cancel_ = nullptr;
    bool outputEdited_ = false, closeWhenCancelled_ = false;
};

} // namespace mvr::studio
